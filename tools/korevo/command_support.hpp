#pragma once
// What the `korevo` subcommands all do on their way in and out: load the
// robot description, a program, a file or a telemetry ring, make the output
// folder, write a file atomically. Each throws CommandError with a message
// that names the file.
#include <functional>
#include <string>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/controller/telemetry.hpp"
#include "korevo/core/program.hpp"

namespace korevo::cli {

config::RobotSetup load_setup_or_throw(const std::string& robot_path, const std::string& profile_override);
void load_program_or_throw(const std::string& path, Program& out);
std::string read_file_or_throw(const std::string& path);
void read_telemetry_or_throw(const std::string& path, controller::TelemetryHeader& header,
                             std::vector<controller::TelemetryRecord>& records);
void make_folder_or_throw(const std::string& dir);
// Temporary file, fsync, rename: a reader never sees half a file.
void write_file_or_throw(const std::string& path, const std::string& text);
// The same, renamed only once `check` accepts the temporary file (it says
// why not otherwise): a file that would not load never replaces one.
void write_checked_or_throw(const std::string& path, const std::string& text,
                            const std::function<bool(const std::string& file, std::string& why)>& check);

}  // namespace korevo::cli
