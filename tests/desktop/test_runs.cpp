// Whole runs: determinism (the same program and seed give bit-identical
// trajectories and fitness on every run and on any thread), the hand-written
// reference controller against the oracle, and no heap allocation per
// simulated step.
#include <gtest/gtest.h>

#include <thread>

#include "../support/counting_allocator.hpp"
#include "korevo/config/config.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/hal/simulated_board.hpp"

namespace korevo::desktop {
namespace {

struct Fixture {
  config::RobotSetup robot;
  RobotModel model;
  Program reference;
};

const Fixture& fixture() {
  static const Fixture s = [] {
    Fixture out;
    config::ConfigError err;
    const std::string root = KOREVO_SOURCE_DIR;
    if (!config::load_setup(root + "/configs/korebot.toml", "", out.robot, err)) throw std::runtime_error(err.message);
    out.model = robot_model(out.robot.robot);
    LoadError lerr;
    if (!load_program_file(root + "/examples/reference-line-follower.kvp", out.reference, lerr))
      throw std::runtime_error(lerr.message);
    return out;
  }();
  return s;
}

struct Outcome {
  RunResult result;
  std::vector<TrajectoryPoint> path;
};

Outcome run_reference(std::uint64_t seed, int run, bool noise) {
  const Fixture& s = fixture();
  const Scenario sn = make_scenario(seed, run);
  PlanarCamera camera(sn.world, s.model.camera);
  SimulationConfig c;
  c.record_trajectory = true;
  c.noise.enabled = noise;
  Simulation sim(sn.index, camera, s.model, {}, c, sn.start, sn.seed);
  auto interp = std::make_unique<Interpreter>(s.robot.profile);
  const RunResult r = run_program(sim, s.reference, *interp, s.model, s.robot.robot.drive_limits());
  return {r, sim.trajectory()};
}

bool identical(const Outcome& a, const Outcome& b) {
  if (a.path.size() != b.path.size() || a.result.visited != b.result.visited) return false;
  for (std::size_t i = 0; i < a.path.size(); ++i) {  // bit for bit: == on doubles, no tolerance
    const TrajectoryPoint &p = a.path[i], &q = b.path[i];
    if (p.t != q.t || p.x != q.x || p.y != q.y || p.heading != q.heading || p.left_mps != q.left_mps ||
        p.right_mps != q.right_mps || p.segment != q.segment || p.distance != q.distance)
      return false;
  }
  return a.result.fitness == b.result.fitness && a.result.frames_used == b.result.frames_used;
}

TEST(Runs, SameProgramAndSeedGiveBitIdenticalRuns) {
  const Outcome a = run_reference(11, 0, true), b = run_reference(11, 0, true);
  ASSERT_GT(a.path.size(), 1000u);
  EXPECT_TRUE(identical(a, b));
  EXPECT_FALSE(identical(a, run_reference(12, 0, true)));  // and the seed matters
}

TEST(Runs, ThreadsGiveTheSameRunsAsOneThread) {
  std::vector<Outcome> serial, parallel(4);
  for (int k = 0; k < 4; ++k) serial.push_back(run_reference(5, k, true));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) threads.emplace_back([k, &parallel] { parallel[k] = run_reference(5, k, true); });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(identical(serial[k], parallel[k])) << "run " << k;
}

TEST(Runs, ReferenceControllerReachesEightyPercentOfTheOracle) {
  const Fixture& s = fixture();
  double sum = 0, sum_oracle = 0;
  for (int k = 0; k < 30; ++k) {
    const Scenario sn = make_scenario(1, k);
    PlanarCamera camera(sn.world, s.model.camera);
    Simulation sim(sn.index, camera, s.model, {}, {}, sn.start, sn.seed);
    auto interp = std::make_unique<Interpreter>(s.robot.profile);
    const double f = run_program(sim, s.reference, *interp, s.model, s.robot.robot.drive_limits()).fitness;
    sum += f;
    std::printf("run %d: %.3f\n", k + 1, f);
    sum_oracle += oracle_fitness(sn, camera, s.model, {}, {}, s.robot.robot.drive_limits()).fitness;
  }
  std::printf("30 seeded lines: reference mean fitness %.3f, oracle %.3f (%.1f%%)\n", sum / 30, sum_oracle / 30,
              100 * sum / sum_oracle);
  EXPECT_GT(sum_oracle / 30, 0.5);  // the oracle follows the line
  EXPECT_GE(sum, 0.8 * sum_oracle);
}

TEST(Runs, ASimulatedStepAllocatesNothing) {
  const Fixture& s = fixture();
  const Scenario sn = make_scenario(3, 0);
  PlanarCamera camera(sn.world, s.model.camera);
  SimulationConfig c;
  c.noise.enabled = true;  // the noisy paths too
  Simulation sim(sn.index, camera, s.model, {}, c, sn.start, sn.seed);
  auto interp = std::make_unique<Interpreter>(s.robot.profile);
  hal::SimulatedCameraTiming timing;
  hal::SimulatedBoard board(sim, timing);
  controller::ControllerConfig cc;
  cc.limits = s.robot.robot.drive_limits();
  controller::Controller loop(board.board(), *interp, cc);
  loop.step(s.reference);
  const long before = test::allocations();
  for (int k = 0; k < 300; ++k) ASSERT_EQ(loop.step(s.reference).status, controller::StepStatus::Ok);
  EXPECT_EQ(test::allocations() - before, 0);
  EXPECT_GT(sim.result().steps, 1000u);  // ten seconds of physics happened
}

}  // namespace
}  // namespace korevo::desktop
