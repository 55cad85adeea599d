#pragma once
// What a run leaves in its folder: stats.csv, the best program of every
// generation (best/gen-NNN.kvp) and of the run (best.kvp), each with its
// provenance; failures.log; at the end the plots (gnuplot) and the paths of
// the best individual on unseen lines (paths/line-K.png), like figures 5
// and 6 of the paper, its assessment on held-out lines (assessment.txt) and
// the validation candidates it was picked among (validation.csv).
#include <string>

#include "korevo/config/config.hpp"
#include "korevo/evolve/checkpoint.hpp"
#include "korevo/evolve/evolver.hpp"

namespace korevo::cli {

class EvolveOutput {
 public:
  EvolveOutput(std::string dir, const evolve::EvolutionConfig& config, const evolve::CheckpointMeta& meta,
               const config::RobotSetup& setup);

  void log_failure(int generation, const std::string& program, const std::string& reason);
  void write_generation(const evolve::EvolutionState& state);
  // `best` is the run's best (Evolver::pick_best's candidate), `validation`
  // its validation fitness (< 0: none); `assess_lines` > 0: assess it on
  // that many held-out lines a scenario.
  void write_final(const evolve::EvolutionState& state, const evolve::Evolver::ValidationCandidate& best,
                   double validation, int assess_lines);
  // validation.csv: each validation candidate of the final pick, best first,
  // with its share in each stage: why the run's best is the one it is.
  void write_validation(const evolve::EvolutionState& state,
                        const std::vector<evolve::Evolver::ValidationCandidate>& candidates);

 private:
  std::string program_file(const evolve::HallOfFameEntry& program, double validation = -1) const;

  std::string dir_;
  const evolve::EvolutionConfig& config_;
  const evolve::CheckpointMeta& meta_;
  const config::RobotSetup& setup_;
};

}  // namespace korevo::cli
