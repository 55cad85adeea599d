// korevo: the desktop side of korevo (evaluation, simulation, evolution,
// calibration against the robot, hardware in the loop) in one command with
// subcommands.
#include <cstdio>

#include "commands.hpp"
#include "korevo/core/interpreter.hpp"

int main(int argc, char** argv) {
  CLI::App app{"korevo: evolve vision-based line-following controllers for the KoreBot"};
  app.set_version_flag("--version", std::string("korevo ") + KOREVO_VERSION + "\ninterpreter storage: " +
                                        std::to_string(korevo::Interpreter::storage_bytes()) + " bytes");
  app.require_subcommand(1);
  korevo::cli::add_eval_command(app);
  korevo::cli::add_generate_command(app);
  korevo::cli::add_arena_command(app);
  korevo::cli::add_render_command(app);
  korevo::cli::add_simulate_command(app);
  korevo::cli::add_evolve_command(app);
  korevo::cli::add_telemetry_command(app);
  korevo::cli::add_fit_profile_command(app);
  korevo::cli::add_fit_motors_command(app);
  korevo::cli::add_hil_command(app);
  korevo::cli::add_replay_command(app);
  korevo::cli::add_compare_frames_command(app);
  korevo::cli::add_assess_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const korevo::cli::CommandError& e) {
    std::fprintf(stderr, "korevo: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "korevo: %s\n", e.what());
    return 1;
  }
  return 0;
}
