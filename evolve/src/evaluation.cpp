#include "korevo/evolve/evaluation.hpp"

#include <algorithm>
#include <exception>
#include <thread>

#include "korevo/desktop/threads.hpp"

namespace korevo::evolve {

namespace {
constexpr std::uint64_t kScenarioStream = 0x5CE7A410;
constexpr double kMinOracle = 0.05;  // an oracle share over a line the oracle hardly scores on means nothing
}  // namespace

int line_epoch(const EvolutionConfig& c, int generation) { return generation / std::max(1, c.lines_every); }

std::uint64_t program_hash(const Program& p) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the nodes
  auto mix = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  for (int i = 0; i < p.count; ++i)
    mix(p.nodes[i].sig), mix(p.nodes[i].size), mix(static_cast<std::uint32_t>(p.nodes[i].value));
  mix(p.mask_count);
  return h;
}

std::vector<int> pool_lines(const Program& program, int generation, int pool, int runs) {
  std::vector<int> order(static_cast<std::size_t>(pool));
  for (int i = 0; i < pool; ++i) order[static_cast<std::size_t>(i)] = i;
  Rng rng = Rng::derive(program_hash(program), static_cast<std::uint64_t>(generation));
  for (int i = 0; i < runs; ++i)  // the first `runs` of a Fisher-Yates shuffle
    std::swap(order[static_cast<std::size_t>(i)],
              order[static_cast<std::size_t>(i + static_cast<int>(rng.below(static_cast<std::uint32_t>(pool - i))))]);
  order.resize(static_cast<std::size_t>(runs));
  return order;
}

GenerationWork make_generation_work(const EvolutionConfig& c, const config::RobotSetup& setup, int generation) {
  const bool validation = generation < 0;
  const int stage_generation = validation ? -1 - generation : generation;
  GenerationWork w{generation, {}, {}, {}, {}};
  const std::uint64_t seed =
      validation
          ? desktop::domain_seed(desktop::LineDomain::Validation, c.seed)
          : desktop::domain_seed(
                desktop::LineDomain::Training,
                Rng::derive(c.seed, kScenarioStream, static_cast<std::uint64_t>(line_epoch(c, generation))).next());
  const int runs = validation ? c.validation_lines : (c.line_pool > 0 ? c.line_pool : c.runs);
  desktop::SimulationConfig clean = c.simulation;
  clean.noise.enabled = false;
  for (int k = 0; k < runs; ++k) {
    w.twins.push_back(validation ? held_out_twin(c, setup.robot, validation_stage(c, stage_generation, k))
                                 : run_twin(c, setup.robot, generation, k));
    // Line k meets stage k mod 3 with validation_stages "every": k / 3 odd
    // leaves every stage half its lines without the envelope.
    if (validation && c.validate_without_noise && (k / 3) % 2 == 1)
      w.twins.back() = w.twins.back().with_simulation(clean);
    w.scenarios.push_back(w.twins.back().scenario(seed, k));
  }
  for (std::size_t k = 0; k < w.scenarios.size(); ++k) {
    const desktop::Twin planar = w.twins[k].with_camera(desktop::kPlanarCamera);
    if (c.camera == desktop::kPlanarCamera) w.shared_cameras.push_back(planar.camera(w.scenarios[k].world));
    if (c.fitness.oracle_share) {
      // The oracle runs on the planar camera: the shared one when there is one
      // (a camera is a texture pyramid, costly to build; rendering leaves it as it was).
      std::unique_ptr<desktop::ViewCamera> own;
      if (w.shared_cameras.empty()) own = planar.camera(w.scenarios[k].world);
      w.oracle.push_back(planar.oracle(w.scenarios[k], own ? *own : *w.shared_cameras.back()).fitness);
    }
  }
  return w;
}

Worker::Worker(const EvolutionConfig& config, const config::RobotSetup& setup, const EvaluationLevers& levers)
    : config_(config), levers_(levers), interpreter_(std::make_unique<Interpreter>(setup.profile)) {
  if (levers.shared_subtrees) {
    shared_ = std::make_unique<SharedSubtrees>();
    interpreter_->share_subtrees(shared_.get());
  }
}

Evaluation Worker::evaluate(const Program& program, const GenerationWork& work) {
  Evaluation e;
  try {
    if (!check_program(program).ok) {
      e.failure = "the program breaks the interpreter's limits";
      return e;
    }
    if (work.shared_cameras.empty() && cameras_generation_ != work.generation) {
      own_cameras_.clear();
      for (const desktop::Scenario& s : work.scenarios) own_cameras_.push_back(work.twins.front().camera(s.world));
      cameras_generation_ = work.generation;
    }
    const bool draw = !levers_.unread_frames || reads_image(program);
    const FitnessWeights& w = config_.fitness;
    double sum = 0, visited = 0;
    std::vector<int> lines;
    if (config_.line_pool > 0 && work.generation >= 0)
      lines = pool_lines(program, work.generation, config_.line_pool, config_.runs);
    else
      for (std::size_t k = 0; k < work.scenarios.size(); ++k) lines.push_back(static_cast<int>(k));
    e.cases.reserve(lines.size());
    for (const int line : lines) {
      const std::size_t k = static_cast<std::size_t>(line);
      const desktop::Scenario& s = work.scenarios[k];
      desktop::ViewCamera& camera = work.shared_cameras.empty() ? *own_cameras_[k] : *work.shared_cameras[k];
      desktop::Simulation sim = work.twins[k].new_simulation(s, camera);
      sim.draw_frames(draw);
      sim.stop_when_complete(levers_.complete_runs_stop && w.near == 0 && w.collinearity == 0);
      const desktop::RunResult r = desktop::run_program(sim, program, *interpreter_);
      if (sim.time_ns() < sim.end_ns()) ++runs_stopped_complete_;
      const double near = r.seconds > 0 ? r.time_near_s / r.seconds : 0;
      double score = w.visited * r.fitness + w.near * near + w.collinearity * r.collinearity * near;
      // A share of what the line allows: a hard line weighs as much as an easy one.
      if (!work.oracle.empty()) score /= std::max(work.oracle[k], kMinOracle);
      e.cases.push_back(score);
      sum += score;
      visited += r.fitness;
    }
    const double n = static_cast<double>(lines.size());
    e.fitness = sum / n;
    e.visited = visited / n;
  } catch (const std::exception& ex) {
    e = Evaluation{};
    e.failure = std::string("evaluation failed: ") + ex.what();
  }
  return e;
}

ThreadEvaluator::ThreadEvaluator(const EvolutionConfig& config, const config::RobotSetup& setup, int threads,
                                 const EvaluationLevers& levers)
    : config_(config), setup_(setup) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int k = 0; k < threads; ++k) workers_.push_back(std::make_unique<Worker>(config, setup, levers));
}

std::string ThreadEvaluator::describe() const { return std::to_string(workers_.size()) + " threads"; }

void ThreadEvaluator::evaluate(const std::vector<const Program*>& programs, int generation,
                               std::vector<Evaluation>& out) {
  const GenerationWork work = make_generation_work(config_, setup_, generation);
  out.assign(programs.size(), Evaluation{});
  std::atomic<std::size_t> next{0};
  auto run = [&](Worker& w) {
    for (std::size_t i = next++; i < programs.size(); i = next++) out[i] = w.evaluate(*programs[i], work);
  };
  desktop::run_on_threads(static_cast<int>(workers_.size()), [&](int k) { run(*workers_[k]); });
}

}  // namespace korevo::evolve
