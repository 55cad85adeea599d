#pragma once
// Whole runs: a scenario (a seeded line and start), an evolved program
// driving the robot through the robot's own controller loop on the simulated
// board, and the oracle that shows the physical limit of a run.
#include <cstdint>
#include <memory>

#include "korevo/controller/controller.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/hal/simulated_board.hpp"
#include "korevo/core/kinematics.hpp"
#include "korevo/core/program.hpp"
#include "korevo/core/shared_subtrees.hpp"
#include "korevo/desktop/simulation.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

// Run `run` of a seed: its own line and its own start (Twin::scenario
// draws them in the twin's world).
struct Scenario {
  std::uint64_t seed = 0;  // the run's seed: noise streams come from it
  World world;
  LineIndex index;
  Pose start;
};
Scenario make_scenario(std::uint64_t seed, int run, const WorldConfig& world = {});

// Which lines a seed may draw: evolution's training lines, the validation
// lines that pick a run's best, and the assessment lines that judge it. A
// domain's seeds carry the domain in their top two bits, so no seed of one
// domain is a seed of another: lines used to assess are never lines evolved
// on, by construction.
enum class LineDomain : std::uint8_t { Training = 0, Validation = 1, Assessment = 2 };
std::uint64_t domain_seed(LineDomain domain, std::uint64_t seed);
LineDomain seed_domain(std::uint64_t seed);

// The simulated board's camera timing for a robot: its image size, frame
// rate and latency.
hal::SimulatedCameraTiming camera_timing(const RobotModel& robot);

// The interpreter the desktop's commands run programs with: the shared
// subtree lever on (shared_subtrees.hpp; exact: the same omega, V and cycles
// as computing every node). The evolver has its own, with a switch.
struct DesktopInterpreter {
  explicit DesktopInterpreter(const CostProfile& profile)
      : interpreter(std::make_unique<Interpreter>(profile)), shared(std::make_unique<SharedSubtrees>()) {
    interpreter->share_subtrees(shared.get());
  }
  Interpreter& operator*() { return *interpreter; }
  Interpreter* operator->() { return interpreter.get(); }

  std::unique_ptr<Interpreter> interpreter;
  std::unique_ptr<SharedSubtrees> shared;
};

// `program` (checked) drives the robot for the run through
// korevo::controller::Controller on a hal::SimulatedBoard; robot time
// advances by the program's cycles under the interpreter's cost profile.
// With `steps`, every step's report is appended to it. With `forget_state`,
// the state primitives' registers and last outputs are zeroed before every
// frame: the program as it would run without memory (korevo assess's "no
// state" column).
RunResult run_program(Simulation& sim, const Program& program, Interpreter& interpreter,
                      std::vector<controller::StepReport>* steps = nullptr, bool forget_state = false);

// Pure pursuit on the true line at the robot's top speed, through the same
// motor model: straight to an entry point on the line, then along the line
// one way to its end, then back to the other end.
struct OracleConfig {
  double lookahead_m = 0.12;  // target point this far along the line ahead of the nearest point
  double control_period_s = 0.01;
  double entry = -1;        // where to join the line, as a fraction of its length; < 0: its nearest point
  int first_direction = 1;  // +1: towards the line's last segment first; -1: towards its first
};
RunResult run_oracle(Simulation& sim, const OracleConfig& config = {});

// The oracle's estimate of the best fitness a run of this length allows is
// Twin::oracle: from the run's start, every combination of six entry points
// (the nearest point, both ends, the quarters) and both directions is
// driven, and the best run is kept.

}  // namespace korevo::desktop
