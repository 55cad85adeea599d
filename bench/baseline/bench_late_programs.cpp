// The late-programs benchmark (bench/bench_simulation.cpp, run20s/late-programs)
// written against the baseline's interfaces (the commit scripts/bench-baseline.sh
// names), so that
// scripts/bench-baseline.sh measures the same workload in both binaries: it
// copies this file into the baseline's worktree and builds it into that
// korevo-bench. Not built in this tree.
#include <benchmark/benchmark.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/evolve/checkpoint.hpp"

namespace {

using namespace korevo;
using namespace korevo::desktop;

// Every tenth program of the final population of docs/results/paper-seed1 in
// the baseline's tree (bench/workload/paper-late-population.json in this one),
// one 20 s run each on line (1, 0) of the search world, black background
// and fog: the baseline has no lever, so only the "off" case.
void BM_late_programs_baseline(benchmark::State& st) {
  static const std::vector<Program> programs = [] {
    evolve::EvolutionState s;
    evolve::CheckpointMeta meta;
    std::string err;
    if (!evolve::load_checkpoint(std::string(KOREVO_SOURCE_DIR) + "/docs/results/paper-seed1/checkpoint.json", s, meta,
                                 err))
      throw std::runtime_error(err);
    std::vector<Program> out;
    for (std::size_t i = 0; i < s.population.size(); i += 10) out.push_back(s.population[i]);
    return out;
  }();
  config::RobotSetup setup;
  config::ConfigError cerr;
  if (!config::load_setup(std::string(KOREVO_SOURCE_DIR) + "/configs/korebot.toml", "", setup, cerr))
    throw std::runtime_error(cerr.message);
  const RobotModel robot = robot_model(setup.robot);
  const Scenario scenario = make_scenario(1, 0);
  PlanarCamera camera(scenario.world, robot.camera);
  ViewSettings view;
  view.background_gray = scenario.world.config.background_gray_black;
  view.fog = true;
  auto interp = std::make_unique<Interpreter>(setup.profile);
  std::int64_t frames = 0;
  for (auto _ : st)
    for (const Program& p : programs) {
      Simulation sim(scenario.index, camera, robot, view, {}, scenario.start, scenario.seed);
      frames += run_program(sim, p, *interp, robot, setup.robot.drive_limits()).frames_used;
    }
  const auto n = static_cast<std::int64_t>(programs.size());
  st.SetItemsProcessed(st.iterations() * n);
  st.counters["frames_per_run"] = static_cast<double>(frames) / static_cast<double>(st.iterations() * n);
  st.counters["realtime_factor"] =
      benchmark::Counter(20.0 * static_cast<double>(st.iterations() * n), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_late_programs_baseline)->Name("run20s/late-programs/0")->Unit(benchmark::kMillisecond);
