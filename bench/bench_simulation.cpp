// Whole simulated runs on one core: 20 s of robot time with the planar
// camera, the program through the robot's controller loop, and the physics
// at 2 ms (docs/benchmarks.md). Goal: at least 1000 times faster than real
// time, 20 ms a run (33 us a frame for camera, program and physics together).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "korevo/files/core_files.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/core/shared_subtrees.hpp"
#include "korevo/desktop/twin.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/evolve/checkpoint.hpp"
#include "korevo/evolve/generator.hpp"

namespace {

using namespace korevo;
using namespace korevo::desktop;

// The pinned workload: the world, the reference controller and the cost
// profile as the speed baseline had them (bench/workload/, the search
// scenario), so that this binary and the baseline's run the same 20 s with the same frames
// (scripts/bench-baseline.sh). The profile is pinned because the robot's
// kernels changed since: cheaper primitives give costly programs more
// frames, which would change the workload, not its speed.
WorldConfig pinned_world() {
  WorldConfig w;
  w.scenario = ScenarioKind::Search;
  return w;
}

struct Bench {
  config::RobotSetup setup;
  Twin twin;
  Program reference;
  Scenario scenario = make_scenario(1, 0, pinned_world());
};

const Bench& bench() {
  static const Bench b = [] {
    Bench out;
    Error err;
    const std::string root = KOREVO_SOURCE_DIR;
    if (!config::load_setup(root + "/configs/korebot.toml", root + "/bench/workload/pxa255-estimated.toml", out.setup,
                            err))
      throw std::runtime_error(err.to_string());
    out.twin = Twin(out.setup.robot, pinned_world());
    Error lerr;
    if (!files::load_program_file(root + "/bench/workload/reference-line-follower.kvp", out.reference, lerr))
      throw std::runtime_error(lerr.to_string());
    return out;
  }();
  return b;
}

// Runs per second are reported; 1 / that is the time of a 20 s run.
void report(benchmark::State& st, std::int64_t frames) {
  st.SetItemsProcessed(st.iterations());
  st.counters["frames_per_run"] = static_cast<double>(frames) / static_cast<double>(st.iterations());
  st.counters["realtime_factor"] =
      benchmark::Counter(20.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

// The pinned reference as `korevo simulate` and `assess` run it (the shared
// subtree lever on), and with every node computed.
void reference_run(benchmark::State& st, bool shared) {
  const Bench& b = bench();
  auto camera = b.twin.camera(b.scenario.world);
  DesktopInterpreter interp(b.setup.profile);
  if (!shared) interp->share_subtrees(nullptr);
  std::int64_t frames = 0;
  for (auto _ : st) {
    Simulation sim = b.twin.new_simulation(b.scenario, *camera);
    frames += run_program(sim, b.reference, *interp).frames_used;
  }
  report(st, frames);
}
void BM_reference_run(benchmark::State& st) { reference_run(st, true); }
void BM_reference_run_unshared(benchmark::State& st) { reference_run(st, false); }

// 20 generated programs (ramped half-and-half, seed 1), one run each.
void BM_generated_runs(benchmark::State& st) {
  const Bench& b = bench();
  auto camera = b.twin.camera(b.scenario.world);
  auto interp = std::make_unique<Interpreter>(b.setup.profile);
  std::vector<Program> programs(20);
  Rng rng(1);
  for (Program& p : programs) evolve::ramped_program(rng, evolve::GeneratorConfig{}, p);
  std::int64_t frames = 0;
  for (auto _ : st)
    for (const Program& p : programs) {
      Simulation sim = b.twin.new_simulation(b.scenario, *camera);
      frames += run_program(sim, p, *interp).frames_used;
    }
  st.SetItemsProcessed(st.iterations() * 20);
  st.counters["frames_per_run"] = static_cast<double>(frames) / static_cast<double>(st.iterations() * 20);
  st.counters["realtime_factor"] =
      benchmark::Counter(20.0 * 20 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

// Every tenth of a final population, one 20 s run each on one line in the
// final stage, with the shared-subtree lever off (0) and on (1). The
// programs, not the camera, take the time here, as in a late generation.
std::vector<Program> every_tenth(const std::string& checkpoint) {
  evolve::EvolutionState s;
  evolve::CheckpointMeta meta;
  Error err;
  if (!evolve::load_checkpoint(std::string(KOREVO_SOURCE_DIR) + "/bench/workload/" + checkpoint, s, meta, err))
    throw std::runtime_error(err.to_string());
  std::vector<Program> out;
  for (std::size_t i = 0; i < s.population.size(); i += 10) out.push_back(s.population[i]);
  return out;
}

void run_population(benchmark::State& st, const std::vector<Program>& programs) {
  const Bench& b = bench();
  auto camera = b.twin.camera(b.scenario.world);
  auto interp = std::make_unique<Interpreter>(b.setup.profile);
  auto shared = std::make_unique<SharedSubtrees>();
  if (st.range(0)) interp->share_subtrees(shared.get());
  const Twin final_stage = b.twin.at_stage(Stage::BlackFog);
  std::int64_t frames = 0;
  for (auto _ : st)
    for (const Program& p : programs) {
      Simulation sim = final_stage.new_simulation(b.scenario, *camera);
      frames += run_program(sim, p, *interp).frames_used;
    }
  const auto n = static_cast<std::int64_t>(programs.size());
  st.SetItemsProcessed(st.iterations() * n);
  st.counters["frames_per_run"] = static_cast<double>(frames) / static_cast<double>(st.iterations() * n);
  st.counters["realtime_factor"] =
      benchmark::Counter(20.0 * static_cast<double>(st.iterations() * n), benchmark::Counter::kIsRate);
  // A label, not a counter: the CSV reporter wants one set of counters for every benchmark.
  st.SetLabel("reused operations a frame: " +
              std::to_string(static_cast<double>(shared->reuses()) / static_cast<double>(frames)));
}

// The late programs of the pinned workload: the final population of a run
// of configs/paper.toml (bench/workload/paper-late-population.json:
// generation 50, 63 nodes and 4.2 STDV a program on average).
void BM_late_programs(benchmark::State& st) {
  static const std::vector<Program> programs = every_tenth("paper-late-population.json");
  run_population(st, programs);
}

// The improved configuration's late programs, which set the main job's
// time: a final population of 20 generations
// (bench/workload/improved-late-population.json: at the depth limit of 12,
// 72 nodes on average).
void BM_improved_programs(benchmark::State& st) {
  static const std::vector<Program> programs = every_tenth("improved-late-population.json");
  run_population(st, programs);
}

// The physics and fitness alone: the oracle's 20 s (no camera, no program).
void BM_oracle_run(benchmark::State& st) {
  const Bench& b = bench();
  auto camera = b.twin.camera(b.scenario.world);
  for (auto _ : st) {
    Simulation sim = b.twin.new_simulation(b.scenario, *camera);
    benchmark::DoNotOptimize(run_oracle(sim).visited);
  }
  report(st, 0);
}

// What a new line costs: the world, its fitness index and the planar
// camera's floor texture (once per line per generation in evolution).
void BM_scenario_setup(benchmark::State& st) {
  const Bench& b = bench();
  int k = 0;
  for (auto _ : st) {
    const Scenario sn = make_scenario(7, k++, pinned_world());
    auto camera = b.twin.camera(sn.world);
    benchmark::DoNotOptimize(camera.get());
  }
  st.SetItemsProcessed(st.iterations());
}

}  // namespace

BENCHMARK(BM_reference_run)->Name("run20s/reference")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_reference_run_unshared)->Name("run20s/reference-unshared")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_generated_runs)->Name("run20s/generated-20")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_late_programs)->Name("run20s/late-programs")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_improved_programs)->Name("run20s/improved-programs")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_oracle_run)->Name("run20s/oracle-physics-only")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_scenario_setup)->Name("scenario/setup")->Unit(benchmark::kMillisecond);
