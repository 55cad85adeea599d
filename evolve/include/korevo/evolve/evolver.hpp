#pragma once
// The generational loop of the seed paper: generation 0 by ramped
// half-and-half; then each generation oversize (breed children from the
// parents) and decimation (keep the N best of parents and children), with
// every individual evaluated on the generation's new lines. Every random
// stream derives from (seed, generation, slot), so the run is a function of
// its configuration: a checkpoint needs no generator state, and a resumed
// run ends bit-identical to one never interrupted.
#include <functional>
#include <string>
#include <vector>

#include "korevo/evolve/evaluation.hpp"

namespace korevo::evolve {

struct GenerationStats {
  int generation = 0;
  std::string stage;                  // the visual stage: gray, black, black+fog
  double best = 0, mean = 0, sd = 0;  // fitness of the population kept
  double best_visited = 0;            // the best individual's phi
  double mean_depth = 0, mean_size = 0;
  int max_depth = 0, max_size = 0;
  long evaluations = 0;  // this generation's
  int failures = 0;      // individuals that could not be evaluated
  double wall_s = 0;     // this generation's wall time
  // The mean fitness of the generation's children as evaluated, before
  // survival keeps the population (generation 0: the initial programs):
  // the statistic of a deme that still holds the oversize step's children,
  // which Open BEAGLE's statistics operator gives when it runs before the
  // decimation (the paper does not say where it ran). Negative: not
  // recorded (checkpoints written before it was).
  double children_mean = -1;
};

// The time the generations left will take: the last three's mean wall time
// (generation 0, which breeds nothing, left out), grown for each generation
// after them by 1/20 of a generation's time at the start. Later generations
// are slower (programs grow, the stages add fog); that growth, fitted to
// the committed runs' stats.csv, puts the median estimate 6% over the time
// the generations took (a flat mean of the last three: 11% under, and under
// half of it at the tenth percentile).
double seconds_left(const std::vector<GenerationStats>& stats, int generations);
// What the run does after its last generation, in seconds at the last
// generation's pace a run: the validation of the final candidates and the
// assessment of the best on `assess_lines` lines a scenario (0: none).
double final_seconds(const GenerationStats& last, const EvolutionConfig& c, int assess_lines);

// A generation's best kept beside the population (evaluation.hall_of_fame),
// with what it scored in its own generation.
struct HallOfFameEntry {
  Program program;
  int generation = 0;
  double fitness = 0, visited = 0;
};

struct EvolutionState {
  int generation = -1;              // the last generation completed
  std::vector<Program> population;  // sorted best first; with demes, deme d in slots [d n, (d + 1) n), each sorted
  std::vector<double> fitness, visited;
  std::vector<std::vector<double>> cases;  // each individual's run scores (lexicase selection)
  std::vector<GenerationStats> stats;      // one per completed generation
  long evaluations = 0;                    // in all
  // Each generation's hall_of_fame best, distinct programs, oldest first:
  // validated with the final candidates, so that a program the last
  // generations lost (a stage they no longer met) can still be the run's best.
  // A restart adds the settled population's validation candidates.
  std::vector<HallOfFameEntry> hall_of_fame;
};

// The `keep` best of the population by fitness (ties: the smaller with
// lexicographic parsimony, then the lower slot), best first: a single
// population's first `keep`, and across the demes when there are several.
std::vector<int> best_of_population(const EvolutionConfig& c, const EvolutionState& s, int keep);

class Evolver {
 public:
  Evolver(const EvolutionConfig& config, Evaluator& evaluator);

  // Makes and evaluates generation 0.
  void initialise(EvolutionState& state);
  // Breeds, evaluates and decimates the next generation; at a restart
  // (evolution.restart_after) draws a new population instead.
  void next_generation(EvolutionState& state);

  // The run's best: with validation_lines, the best of the population's
  // validation_candidates and the hall of fame on the validation lines
  // (never trained on) in the last generation's stage; else the
  // population's best. Returns its row in last_validation(). `score` is its
  // mean validation fitness (-1 without validation). With `acceptable`, the
  // candidates are tried best first and the first it accepts wins (a
  // follower over a program whose omega ignores the line); when it accepts
  // none, the best again, and `accepted` (when given) says so.
  int pick_best(const EvolutionState& state, double* score = nullptr,
                const std::function<bool(const Program&)>& acceptable = nullptr, bool* accepted = nullptr);

  // Each candidate of the last pick_best, best first: what picked the run's best.
  struct ValidationCandidate {
    int individual = -1;   // its slot in the last generation; -1: from the hall of fame
    int hall = -1;         // its place in the hall of fame; -1: from the population
    double mean = 0;       // over every validation line: what ranks them
    double stage[3] = {};  // over the lines of each stage (desktop::kStages; -1: none in it)
    int probe = 0;         // 1 accepted, -1 refused, 0 not asked (a better one was accepted)
  };
  const std::vector<ValidationCandidate>& last_validation() const { return last_validation_; }
  // A candidate's program, generation (the last for the population's) and
  // training fitness and visited share there.
  static HallOfFameEntry candidate(const EvolutionState& state, const ValidationCandidate& c);

  // Called for each individual that could not be evaluated.
  std::function<void(int generation, const std::string& program, const std::string& reason)> on_failure;

  // Distinct programs the last generation evaluated (identical ones share
  // one evaluation: it depends on nothing but the program and the
  // generation's lines and starts).
  long last_distinct() const { return last_distinct_; }
  // Programs the last pick_best ran on the validation lines: the candidates
  // no earlier pick of this Evolver had validated.
  long last_validated() const { return last_validated_; }

 private:
  // Draws, evaluates and keeps a population as generation g (0, or a restart's).
  void start_population(EvolutionState& s, int g);
  void evaluate_distinct(const std::vector<const Program*>& batch, int generation, std::vector<Evaluation>& out);
  // The population's `best` best join the hall of fame (those not in it).
  void enter_hall_of_fame(EvolutionState& s, int best) const;
  GenerationStats summarise(const EvolutionState& s, int generation, long evaluations, int failures,
                            double children_mean, double wall_s) const;

  const EvolutionConfig& config_;
  Evaluator& evaluator_;
  long last_distinct_ = 0;
  std::vector<ValidationCandidate> last_validation_;
  // Every program a pick validated, with its scores: `key` -1 when the
  // validation lines' stages do not depend on the generation, else the
  // generation they were drawn for.
  struct Validated {
    Program program;
    int key = -1;
    double mean = 0, stage[3] = {};
  };
  std::vector<Validated> validated_;
  long last_validated_ = 0;
};

}  // namespace korevo::evolve
