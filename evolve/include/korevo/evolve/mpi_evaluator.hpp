#pragma once
// Evaluation on a cluster through MPI (Open MPI): rank 0 breeds and hands
// out individuals one at a time to the other ranks as they finish (dynamic
// load balancing); each evaluating rank owns its worker. Started the usual
// way, `mpirun -np K korevo evolve --mpi ...` or Slurm's `srun`. Without MPI
// at build time (KOREVO_MPI off) asking for it is an error.
#include <memory>

#include "korevo/evolve/evaluation.hpp"

namespace korevo::evolve {

#if KOREVO_HAS_MPI
inline constexpr bool kMpiAvailable = true;
#else
inline constexpr bool kMpiAvailable = false;
#endif

// MPI_Init on construction when `use` is set, MPI_Finalize on destruction.
class MpiSession {
 public:
  explicit MpiSession(bool use);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }
  bool is_root() const { return rank_ == 0; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

// Rank 0's evaluator: needs at least one other rank.
std::unique_ptr<Evaluator> make_mpi_evaluator(const EvolutionConfig& config, const config::RobotSetup& setup,
                                              MpiSession& session);
// The other ranks: evaluate what rank 0 sends until it says stop.
void serve_mpi_evaluations(const EvolutionConfig& config, const config::RobotSetup& setup, MpiSession& session,
                           const EvaluationLevers& levers = {});

}  // namespace korevo::evolve
