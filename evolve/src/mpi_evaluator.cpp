#include "korevo/evolve/mpi_evaluator.hpp"

#include <cstring>
#include <stdexcept>

#include "korevo/core/program_text.hpp"

#if KOREVO_HAS_MPI
#include <mpi.h>
#endif

namespace korevo::evolve {

#if KOREVO_HAS_MPI
namespace {

enum Tag : int { kTask = 1, kResult = 2, kStop = 3 };
constexpr int kMaxMessage = 1 << 20;  // a program's text is far smaller (kMaxProgramFileBytes)

// Task: generation (int32), index (int32), the program's expression.
// Result: index (int32), fitness and visited (two doubles), the number of
// cases (int32) and each case (doubles), the failure text.
std::vector<char> task_message(int generation, int index, const Program& p) {
  const std::string text = format_expression(p);
  std::vector<char> m(8 + text.size());
  std::memcpy(m.data(), &generation, 4);
  std::memcpy(m.data() + 4, &index, 4);
  std::memcpy(m.data() + 8, text.data(), text.size());
  return m;
}

class MpiEvaluator final : public Evaluator {
 public:
  explicit MpiEvaluator(MpiSession& s) : session_(s) {
    if (s.size() < 2) throw std::runtime_error("--mpi needs at least 2 ranks: rank 0 breeds, the others evaluate");
  }
  ~MpiEvaluator() override {
    for (int r = 1; r < session_.size(); ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, kStop, MPI_COMM_WORLD);
  }

  std::string describe() const override { return std::to_string(session_.size() - 1) + " MPI evaluating ranks"; }

  void evaluate(const std::vector<const Program*>& programs, int generation, std::vector<Evaluation>& out) override {
    out.assign(programs.size(), Evaluation{});
    std::size_t next = 0, pending = 0;
    auto send = [&](int rank) {
      const std::vector<char> m = task_message(generation, static_cast<int>(next), *programs[next]);
      MPI_Send(m.data(), static_cast<int>(m.size()), MPI_CHAR, rank, kTask, MPI_COMM_WORLD);
      ++next;
      ++pending;
    };
    for (int r = 1; r < session_.size() && next < programs.size(); ++r) send(r);
    std::vector<char> buf(kMaxMessage);
    while (pending > 0) {
      MPI_Status st;
      MPI_Recv(buf.data(), kMaxMessage, MPI_CHAR, MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &st);
      int n = 0;
      MPI_Get_count(&st, MPI_CHAR, &n);
      --pending;
      int index = -1, cases = -1;
      if (n >= 24) {
        std::memcpy(&index, buf.data(), 4);
        std::memcpy(&cases, buf.data() + 20, 4);
      }
      if (index < 0 || static_cast<std::size_t>(index) >= out.size() || cases < 0 || cases > 100000 ||
          24 + 8 * static_cast<std::int64_t>(cases) > n)
        throw std::runtime_error("MPI: malformed result from rank " + std::to_string(st.MPI_SOURCE));
      Evaluation& e = out[static_cast<std::size_t>(index)];
      std::memcpy(&e.fitness, buf.data() + 4, 8);
      std::memcpy(&e.visited, buf.data() + 12, 8);
      e.cases.resize(static_cast<std::size_t>(cases));
      if (cases > 0) std::memcpy(e.cases.data(), buf.data() + 24, 8 * static_cast<std::size_t>(cases));
      const std::size_t text_at = 24 + 8 * static_cast<std::size_t>(cases);
      e.failure.assign(buf.data() + text_at, static_cast<std::size_t>(n) - text_at);
      if (next < programs.size()) send(st.MPI_SOURCE);
    }
  }

 private:
  MpiSession& session_;
};

}  // namespace

MpiSession::MpiSession(bool use) {
  if (!use) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

std::unique_ptr<Evaluator> make_mpi_evaluator(const EvolutionConfig&, const config::RobotSetup&, MpiSession& s) {
  return s.is_root() ? std::make_unique<MpiEvaluator>(s) : nullptr;
}

void serve_mpi_evaluations(const EvolutionConfig& config, const config::RobotSetup& setup, MpiSession&,
                           const EvaluationLevers& levers) {
  Worker worker(config, setup, levers);
  std::unique_ptr<GenerationWork> work;
  std::vector<char> buf(kMaxMessage);
  for (;;) {
    MPI_Status st;
    MPI_Recv(buf.data(), kMaxMessage, MPI_CHAR, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kStop) return;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    int generation = 0, index = -1;
    Evaluation e;
    Program p;
    if (st.MPI_TAG != kTask || n < 8) {
      e.failure = "MPI: malformed task";
    } else {
      std::memcpy(&generation, buf.data(), 4);
      std::memcpy(&index, buf.data() + 4, 4);
      Error le;
      if (!parse_expression(std::string_view(buf.data() + 8, static_cast<std::size_t>(n - 8)), p, le)) {
        e.failure = "MPI: the program does not parse: " + le.to_string();
      } else {
        if (!work || work->generation != generation)
          work = std::make_unique<GenerationWork>(make_generation_work(config, setup, generation));
        e = worker.evaluate(p, *work);
      }
    }
    const int cases = static_cast<int>(e.cases.size());
    const std::size_t text_at = 24 + 8 * e.cases.size();
    std::vector<char> m(text_at + e.failure.size());
    std::memcpy(m.data(), &index, 4);
    std::memcpy(m.data() + 4, &e.fitness, 8);
    std::memcpy(m.data() + 12, &e.visited, 8);
    std::memcpy(m.data() + 20, &cases, 4);
    if (cases > 0) std::memcpy(m.data() + 24, e.cases.data(), 8 * e.cases.size());
    std::memcpy(m.data() + text_at, e.failure.data(), e.failure.size());
    MPI_Send(m.data(), static_cast<int>(m.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
  }
}

#else

MpiSession::MpiSession(bool use) {
  if (use) throw std::runtime_error("--mpi: this build has no MPI (install libopenmpi-dev and reconfigure)");
}
MpiSession::~MpiSession() = default;
std::unique_ptr<Evaluator> make_mpi_evaluator(const EvolutionConfig&, const config::RobotSetup&, MpiSession&) {
  throw std::runtime_error("--mpi: this build has no MPI");
}
void serve_mpi_evaluations(const EvolutionConfig&, const config::RobotSetup&, MpiSession&, const EvaluationLevers&) {
  throw std::runtime_error("--mpi: this build has no MPI");
}

#endif

}  // namespace korevo::evolve
