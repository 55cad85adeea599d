#pragma once
// Each `korevo` subcommand registers itself on the application and runs from
// its callback; a failing command throws CommandError with its message.
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace korevo::cli {

struct CommandError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void add_eval_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_arena_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_evolve_command(CLI::App& app);
void add_telemetry_command(CLI::App& app);
void add_fit_profile_command(CLI::App& app);
void add_fit_motors_command(CLI::App& app);
void add_hil_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_compare_frames_command(CLI::App& app);
void add_assess_command(CLI::App& app);

}  // namespace korevo::cli
