#include "command_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/files/file_write.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/core/program_text.hpp"

namespace korevo::cli {

config::RobotSetup load_setup_or_throw(const std::string& robot_path, const std::string& profile_override) {
  config::RobotSetup setup;
  Error err;
  if (!config::load_setup(robot_path, profile_override, setup, err)) throw CommandError(err.to_string());
  return setup;
}

void load_program_or_throw(const std::string& path, Program& out) {
  Error err;
  if (!files::load_program_file(path, out, err)) throw CommandError(err.to_string());
}

std::string read_file_or_throw(const std::string& path, std::size_t max_bytes, const char* what) {
  std::string text;
  Error err;
  if (!files::read_file_bounded(path, max_bytes, what, text, err)) throw CommandError(err.to_string());
  return text;
}

void read_telemetry_or_throw(const std::string& path, controller::TelemetryHeader& header,
                             std::vector<controller::TelemetryRecord>& records) {
  Error err;
  if (!controller::read_telemetry(read_file_or_throw(path, std::size_t{256} << 20, "a telemetry file"), header, records,
                                  err)) {
    err.file = path;
    throw CommandError(err.to_string());
  }
}

void make_folder_or_throw(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CommandError(dir + ": " + ec.message());
}

void write_file_or_throw(const std::string& path, const std::string& text) {
  Error err;
  if (!files::write_file(path, text, err)) throw CommandError(err.to_string());
}

void write_checked_or_throw(const std::string& path, const std::string& text,
                            const std::function<bool(const std::string& file, Error& why)>& check) {
  Error err;
  const auto loads = [&check](const std::string& draft, Error& why) {
    if (check(draft, why)) return true;
    why = Error{"", 0, 0, "the result does not load: " + why.to_string()};
    return false;
  };
  if (!files::write_file(path, text, err, loads)) throw CommandError(err.to_string());
}

std::string duration_text(double s) {
  char b[32];
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else if (s >= 60)
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(b, sizeof b, "%.0fs", s);
  return b;
}

namespace {
double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressLine::ProgressLine(std::string what, std::string unit)
    : what_(std::move(what)), unit_(std::move(unit)), terminal_(isatty(STDERR_FILENO) != 0), start_s_(monotonic_s()) {}

void ProgressLine::finish() {
  if (shown_) std::fprintf(stderr, "\r\033[K"), std::fflush(stderr);
  shown_ = false;
}

void ProgressLine::update(long done, long total) {
  if (!terminal_ || total <= 0) return;
  const double now = monotonic_s();
  if (done < total && now - last_s_ < 0.25) return;  // a few redraws a second
  last_s_ = now;
  const double spent = now - start_s_,
               left = done > 0 ? spent / static_cast<double>(done) * static_cast<double>(total - done) : 0;
  std::fprintf(stderr, "\r\033[K%s: %ld/%ld %s, %s left", what_.c_str(), done, total, unit_.c_str(),
               done > 0 ? duration_text(left).c_str() : "?");
  std::fflush(stderr);
  shown_ = true;
}

void WorldOptions::declare(CLI::App* cmd, const char* default_background, bool camera_option) {
  background = default_background;
  if (camera_option)
    cmd->add_option("--camera", camera, "renderer: planar (ray-plane, fast) or osmesa (rasterised with OSMesa)")
        ->check(CLI::IsMember({desktop::kPlanarCamera, desktop::kOsmesaCamera}))
        ->capture_default_str();
  cmd->add_option("--world", file,
                  "world file (configs/worlds/*.toml: floor, spots, line, scenario, fog, camera "
                  "noise; default: the built-in paper world)");
  cmd->add_option("--scenario", scenario,
                  "paper (the line begins at the robot) or search (the line lies on a ring "
                  "around the robot's start); default: the world file's")
      ->check(CLI::IsMember({"paper", "search"}));
  cmd->add_option("--background", background, "outside the floor: gray (first stage) or black")
      ->check(CLI::IsMember({"gray", "black"}))
      ->capture_default_str();
  cmd->add_flag("--fog", fog,
                "linear fog towards the background with depth (the last stage; needs --background black "
                "to be the paper's)");
}

desktop::WorldConfig WorldOptions::load() const {
  desktop::WorldConfig world;
  Error err;
  if (!file.empty() && !desktop::load_world(file, world, err)) throw CommandError(err.to_string());
  if (!scenario.empty()) desktop::parse_scenario(scenario, world.scenario);
  return world;
}

void warn_world_provenance(const std::string& program_path, const desktop::WorldConfig& world) {
  std::string text;
  Error unread;  // a program that does not read is refused where it is loaded
  if (!files::read_file_bounded(program_path, kMaxProgramFileBytes, "a program file", text, unread)) return;
  const config::Provenance p = config::read_provenance(text);
  const std::string here = desktop::world_hash(world);
  if (!p.world.empty() && p.world != here)
    std::fprintf(stderr, "warning: %s was evolved in another world (hash %s; this one is %s)\n", program_path.c_str(),
                 p.world.c_str(), here.c_str());
}

desktop::Twin WorldOptions::twin(const config::RobotDescription& robot,
                                 const desktop::SimulationConfig& simulation) const {
  return desktop::Twin(robot, load(), stage(), simulation, camera);
}

desktop::Stage WorldOptions::stage() const {
  if (background == "gray") {
    if (fog)
      throw CommandError("--fog with --background gray is no stage of the paper's: use --background black --fog");
    return desktop::Stage::Gray;
  }
  return fog ? desktop::Stage::BlackFog : desktop::Stage::Black;
}

}  // namespace korevo::cli
