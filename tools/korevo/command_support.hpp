#pragma once
// What the `korevo` subcommands all do on their way in and out: load the
// robot description, a program, a file or a telemetry ring, make the output
// folder, write a file atomically. Each throws CommandError with a message
// that names the file.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/controller/telemetry.hpp"
#include "korevo/core/error.hpp"
#include "korevo/core/program.hpp"
#include "korevo/desktop/twin.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::cli {

config::RobotSetup load_setup_or_throw(const std::string& robot_path, const std::string& profile_override);
void load_program_or_throw(const std::string& path, Program& out);
// The whole file, of at most max_bytes (the limit for `what`).
std::string read_file_or_throw(const std::string& path, std::size_t max_bytes, const char* what);
void read_telemetry_or_throw(const std::string& path, controller::TelemetryHeader& header,
                             std::vector<controller::TelemetryRecord>& records);
void make_folder_or_throw(const std::string& dir);
// By files::write_file's rule: a file whole or not at all (its mode kept),
// a symlink's target, a device or pipe written into.
void write_file_or_throw(const std::string& path, const std::string& text);
// The same, written only once `check` accepts the draft (it says why not
// otherwise): a file that would not load never replaces one.
void write_checked_or_throw(const std::string& path, const std::string& text,
                            const std::function<bool(const std::string& file, Error& why)>& check);

// "42s", "3m07s", "1h05m": a time as a progress line shows it.
std::string duration_text(double seconds);

// A progress line for a long command ("assess: 37/180 lines, 1m12s left"),
// redrawn in place on standard error when it is a terminal; nothing at all
// when it is not (a log or a pipe gets only the command's results). The
// time left is the pace so far times the work left.
class ProgressLine {
 public:
  ProgressLine(std::string what, std::string unit);
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  void update(long done, long total);
  void finish();  // clears the line, before the command prints its results

 private:
  std::string what_, unit_;
  bool shown_ = false, terminal_;
  double start_s_, last_s_ = -1;
};

// The world options every command that builds a twin declares: the world
// file, the scenario, the stage and (where the command offers a choice) the
// camera. The file wins over the built-in defaults
// (configs/worlds/paper.toml), an option over the file.
struct WorldOptions {
  std::string file;                 // empty: the built-in defaults
  std::string scenario;             // empty: the file's
  std::string background = "gray";  // gray (first stage) or black
  bool fog = false;
  std::string camera = desktop::kPlanarCamera;
  // With `camera_option`, --camera too; otherwise the twin sees with the planar camera.
  void declare(CLI::App* cmd, const char* default_background = "gray", bool camera_option = false);
  desktop::WorldConfig load() const;  // throws CommandError naming the file and key
  desktop::Stage stage() const;
  // The twin of these options: the robot, the world and stage, `simulation`.
  desktop::Twin twin(const config::RobotDescription& robot, const desktop::SimulationConfig& simulation = {}) const;
};

// Warns on stderr when the program's provenance names another world than
// `world` (a program evolved in one world, run in another).
void warn_world_provenance(const std::string& program_path, const desktop::WorldConfig& world);

}  // namespace korevo::cli
