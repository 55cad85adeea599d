#include "command_support.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "korevo/config/file_write.hpp"
#include "korevo/core/program_text.hpp"

namespace korevo::cli {

config::RobotSetup load_setup_or_throw(const std::string& robot_path, const std::string& profile_override) {
  config::RobotSetup setup;
  config::ConfigError err;
  if (!config::load_setup(robot_path, profile_override, setup, err)) throw CommandError(err.message);
  return setup;
}

void load_program_or_throw(const std::string& path, Program& out) {
  LoadError err;
  if (!load_program_file(path, out, err)) throw CommandError(err.to_string(path));
}

std::string read_file_or_throw(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CommandError(path + ": cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw CommandError(path + ": cannot read");
  return ss.str();
}

void read_telemetry_or_throw(const std::string& path, controller::TelemetryHeader& header,
                             std::vector<controller::TelemetryRecord>& records) {
  std::string err;
  if (!controller::read_telemetry(read_file_or_throw(path), header, records, err)) throw CommandError(path + ": " + err);
}

void make_folder_or_throw(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CommandError(dir + ": " + ec.message());
}

void write_file_or_throw(const std::string& path, const std::string& text) {
  std::string err;
  if (!config::write_file_atomically(path, text, err)) throw CommandError(err);
}

void write_checked_or_throw(const std::string& path, const std::string& text,
                            const std::function<bool(const std::string& file, std::string& why)>& check) {
  const std::string draft = path + ".draft";
  write_file_or_throw(draft, text);
  std::string why;
  if (!check(draft, why)) {
    std::filesystem::remove(draft);
    throw CommandError(path + ": not written, the result does not load: " + why);
  }
  std::error_code ec;
  std::filesystem::rename(draft, path, ec);
  if (ec) throw CommandError(path + ": " + ec.message());
}

}  // namespace korevo::cli
