// The evolver's loop with a stand-in evaluator: identical programs of a
// generation are evaluated once and share the result; decimation keeps the
// best.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "korevo/core/program_text.hpp"
#include "korevo/evolve/evolution_config.hpp"
#include "korevo/evolve/evolver.hpp"

namespace korevo::evolve {
namespace {

// Fitness from the program's text alone, and a record of what was asked.
class TextEvaluator final : public Evaluator {
 public:
  void evaluate(const std::vector<const Program*>& programs, int, std::vector<Evaluation>& out) override {
    out.clear();
    for (const Program* p : programs) {
      const std::string text = format_expression(*p);
      asked.push_back(text);
      const double f = static_cast<double>(std::hash<std::string>{}(text) % 1000) / 1000.0;
      out.push_back({f, f, {}});
    }
  }
  std::string describe() const override { return "text"; }
  std::vector<std::string> asked;
};

TEST(Evolver, IdenticalProgramsAreEvaluatedOnceAndShareTheirScore) {
  EvolutionConfig c;
  config::ConfigError err;
  ASSERT_TRUE(load_evolution_config(std::string(KOREVO_SOURCE_DIR) + "/tests/evolve/tiny.toml", c, err)) << err.message;
  TextEvaluator ev;
  Evolver evolver(c, ev);
  EvolutionState s;
  evolver.initialise(s);
  long duplicates = 0;
  for (int g = 1; g <= 3; ++g) {
    ev.asked.clear();
    evolver.next_generation(s);
    const std::set<std::string> unique(ev.asked.begin(), ev.asked.end());
    EXPECT_EQ(unique.size(), ev.asked.size()) << "a program was evaluated twice in generation " << g;
    EXPECT_EQ(evolver.last_distinct(), static_cast<long>(ev.asked.size()));
    const long batch = c.children() + (c.reevaluate_parents ? c.population : 0);
    duplicates += batch - static_cast<long>(ev.asked.size());
    EXPECT_EQ(s.stats.back().evaluations, batch) << "every individual still counts as evaluated";
    // Every survivor carries its own program's score, duplicates included.
    for (std::size_t i = 0; i < s.population.size(); ++i) {
      const std::string text = format_expression(s.population[i]);
      EXPECT_DOUBLE_EQ(s.fitness[i], static_cast<double>(std::hash<std::string>{}(text) % 1000) / 1000.0);
      if (i > 0) {
        EXPECT_GE(s.fitness[i - 1], s.fitness[i]) << "sorted best first";
      }
    }
  }
  EXPECT_GT(duplicates, 0) << "breeding makes some clones (failed operations pass the parent on)";
}

}  // namespace
}  // namespace korevo::evolve
