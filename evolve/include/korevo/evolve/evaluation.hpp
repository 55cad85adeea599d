#pragma once
// Evaluating individuals: every individual of a generation meets the same q
// lines and starts (new ones each generation), in the generation's visual
// stage. An evaluation depends only on the program, the seed and the
// generation, never on the worker that runs it, so any spread of the work
// (one thread, many, MPI ranks) gives the same fitness bit for bit.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/shared_subtrees.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/evolve/evolution_config.hpp"

namespace korevo::evolve {

// The generation's lines and starts, each run's twin (its stage), the
// oracle's fitness on each line when the fitness is a share of it, and the
// planar cameras over them (read-only, shared by every worker). A negative
// generation -1 - g names the validation lines met in generation g's stages
// (LineDomain::Validation).
// FNV-1a over a program's nodes: equal programs, equal hash.
std::uint64_t program_hash(const Program& program);
// The lines of a line pool (evaluation.line_pool) an individual runs on in
// `generation`: `runs` distinct indices into the pool, a function of the
// program and the generation only.
std::vector<int> pool_lines(const Program& program, int generation, int pool, int runs);

struct GenerationWork {
  int generation = 0;
  std::vector<desktop::Twin> twins;  // per scenario
  std::vector<desktop::Scenario> scenarios;
  std::vector<double> oracle;                                        // per scenario; empty unless fitness.oracle_share
  std::vector<std::unique_ptr<desktop::ViewCamera>> shared_cameras;  // planar only; OSMesa cameras are per worker
};
GenerationWork make_generation_work(const EvolutionConfig& config, const config::RobotSetup& setup, int generation);
inline int validation_generation(int g) { return -1 - g; }
// The lines a generation meets change every `lines_every` generations.
int line_epoch(const EvolutionConfig& config, int generation);

struct Evaluation {
  double fitness = 0;         // the weighted fitness terms, mean over the runs
  double visited = 0;         // phi, mean over the runs (the paper's fitness)
  std::vector<double> cases;  // each run's score (the terms of the fitness), for lexicase selection
  std::string failure;        // why the individual could not be evaluated (it then has fitness 0)
};

// Exact speed levers: each changes how fast an evaluation runs, never its
// result (tests/commands/evolve.sh compares the checkpoints with each on and
// off), so they are switches of the command, not of the run's configuration.
struct EvaluationLevers {
  bool shared_subtrees = true;  // repeated matrix subtrees computed once a frame (core/shared_subtrees.hpp)
  bool unread_frames = true;    // no drawing of frames for programs that never read IMAGE (Simulation::draw_frames)
  // A run ends once every segment is visited (Simulation::stop_when_complete),
  // when the fitness is of visited segments alone (fitness.near and
  // fitness.collinearity 0): the rest of the run cannot change its score.
  bool complete_runs_stop = true;
};

// One worker's own interpreter and cameras.
class Worker {
 public:
  Worker(const EvolutionConfig& config, const config::RobotSetup& setup, const EvaluationLevers& levers = {});
  Evaluation evaluate(const Program& program, const GenerationWork& work);
  // Runs this worker ended early, complete (EvaluationLevers::complete_runs_stop).
  long runs_stopped_complete() const { return runs_stopped_complete_; }

 private:
  const EvolutionConfig& config_;
  EvaluationLevers levers_;
  std::unique_ptr<Interpreter> interpreter_;
  std::unique_ptr<SharedSubtrees> shared_;
  int cameras_generation_ = -1;
  long runs_stopped_complete_ = 0;
  std::vector<std::unique_ptr<desktop::ViewCamera>> own_cameras_;  // OSMesa: one context per worker
};

// Evaluates a batch: implemented by threads here and by MPI ranks (mpi_evaluator.hpp).
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual void evaluate(const std::vector<const Program*>& programs, int generation, std::vector<Evaluation>& out) = 0;
  virtual std::string describe() const = 0;
};

// All cores by default: `threads` workers pull individuals from a shared
// counter (0: the machine's hardware threads).
class ThreadEvaluator final : public Evaluator {
 public:
  ThreadEvaluator(const EvolutionConfig& config, const config::RobotSetup& setup, int threads,
                  const EvaluationLevers& levers = {});
  void evaluate(const std::vector<const Program*>& programs, int generation, std::vector<Evaluation>& out) override;
  std::string describe() const override;

 private:
  const EvolutionConfig& config_;
  const config::RobotSetup& setup_;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace korevo::evolve
