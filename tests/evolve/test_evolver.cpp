// The evolver's loop with a stand-in evaluator: identical programs of a
// generation are evaluated once and share the result; decimation keeps the
// best.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "korevo/config/provenance.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/evolve/checkpoint.hpp"
#include "korevo/evolve/evaluation.hpp"
#include "korevo/evolve/evolution_config.hpp"
#include "korevo/evolve/evolver.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/files/file_read.hpp"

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
      out.push_back({f, f, {}, {}});
    }
  }
  std::string describe() const override { return "text"; }
  std::vector<std::string> asked;
};

// tests/evolve/tiny.toml: seconds, not minutes, and every stage.
void load_tiny(EvolutionConfig& c) {
  Error err;
  ASSERT_TRUE(load_evolution_config(std::string(KOREVO_SOURCE_DIR "/tests/evolve/tiny.toml"), c, err))
      << err.to_string();
}

// Writes s as a run's checkpoint in a fresh `dir` and reads it back into `back`.
void through_checkpoint(const EvolutionState& s, const std::string& dir, EvolutionState& back) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  CheckpointMeta meta, back_meta;
  meta.config_text = "format = \"korevo-evolution 1\"\n";
  meta.config_name = "c.toml";
  Error err;
  ASSERT_TRUE(save_checkpoint(dir, s, meta, err)) << err.to_string();
  ASSERT_TRUE(load_checkpoint(dir + "/" + kCheckpointFile, back, back_meta, err)) << err.to_string();
}

// A line pool gives each individual its own lines: distinct, in the pool,
// the same for the same program and generation, others for others.
TEST(Evolver, ALinePoolGivesEachProgramItsOwnLines) {
  Program a, b;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT 0 0.3)", a, err));
  ASSERT_TRUE(parse_expression("(ROOT 0.1 0.3)", b, err));
  std::set<std::vector<int>> seen;
  for (int g = 0; g < 20; ++g) {
    const std::vector<int> lines = pool_lines(a, g, 30, 3);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(std::set<int>(lines.begin(), lines.end()).size(), 3u) << g;
    for (const int k : lines) EXPECT_TRUE(k >= 0 && k < 30) << k;
    EXPECT_EQ(pool_lines(a, g, 30, 3), lines);
    seen.insert(lines);
    seen.insert(pool_lines(b, g, 30, 3));
  }
  EXPECT_GT(seen.size(), 30u);  // 40 draws of 3 lines from 30: hardly any twice
  const std::vector<int> all = pool_lines(a, 5, 4, 4);
  EXPECT_EQ(std::set<int>(all.begin(), all.end()), (std::set<int>{0, 1, 2, 3}));
}

TEST(Evolver, IdenticalProgramsAreEvaluatedOnceAndShareTheirScore) {
  EvolutionConfig c;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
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

// children_mean is the mean of the children as evaluated, before
// decimation keeps the best of parents and children: never above the kept
// population's mean, and below it once selection bites. Generation 0 keeps
// every initial program, so there the two agree.
TEST(Evolver, TheChildrenMeanIsTakenBeforeSurvival) {
  EvolutionConfig c;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  ASSERT_EQ(c.survival, Survival::Decimate);
  TextEvaluator ev;
  Evolver evolver(c, ev);
  EvolutionState s;
  evolver.initialise(s);
  EXPECT_DOUBLE_EQ(s.stats[0].children_mean, s.stats[0].mean);
  bool below = false;
  for (int g = 1; g <= 3; ++g) {
    evolver.next_generation(s);
    const GenerationStats& st = s.stats.back();
    EXPECT_GE(st.children_mean, 0);
    EXPECT_LE(st.children_mean, st.mean + 1e-12) << "generation " << g;
    below = below || st.children_mean < st.mean - 0.01;
  }
  EXPECT_TRUE(below) << "decimation kept no better population than its children";
}

// initialisation.initial_ratio: generation 0 evaluates ratio x N programs,
// the first N of them those a ratio of 1 draws, and keeps the N best
// (decimation): never worse than ratio 1's population, one for one.
TEST(Evolver, AnInitialRatioDrawsMoreAndKeepsThePopulationsBest) {
  EvolutionConfig c;
  Error err;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  ASSERT_EQ(c.survival, Survival::Decimate);
  TextEvaluator plain_ev, more_ev;
  Evolver plain(c, plain_ev);
  EvolutionState p;
  plain.initialise(p);
  EvolutionConfig m = c;
  m.initial_ratio = 3;
  Evolver more(m, more_ev);
  EvolutionState s;
  more.initialise(s);
  ASSERT_EQ(s.population.size(), p.population.size());
  EXPECT_EQ(s.stats[0].evaluations, 3L * c.population);
  // Distinct programs are asked in the order drawn: ratio 1's come first.
  ASSERT_GT(more_ev.asked.size(), plain_ev.asked.size());
  for (std::size_t i = 0; i < plain_ev.asked.size(); ++i) EXPECT_EQ(more_ev.asked[i], plain_ev.asked[i]) << i;
  for (std::size_t i = 0; i < s.population.size(); ++i) EXPECT_GE(s.fitness[i], p.fitness[i]) << i;
  EXPECT_GT(s.stats[0].mean, p.stats[0].mean);
  EXPECT_LT(s.stats[0].children_mean, s.stats[0].mean) << "the mean of all drawn, before survival";
  EvolutionConfig bad;
  EXPECT_FALSE(parse_evolution_config("format = \"korevo-evolution 1\"\n[initialisation]\ninitial_ratio = 0\n",
                                      "bad.toml", bad, err));
  EXPECT_NE(err.to_string().find("initialisation.initial_ratio: must be in [1, 100] (it is 0)"), std::string::npos)
      << err.to_string();
}

// Islands: each deme breeds from its own parents and keeps its own
// survivors, so without migration no CONV mask drawn in one deme's
// generation 0 (each is a random 3x3 to 7x7 draw: a tag of its deme) ever
// reaches another; with migration every generation, each deme's best goes
// to the next and the population's best is in both demes.
std::set<std::string> deme_masks(const EvolutionState& s, int deme, int size) {
  std::set<std::string> out;
  for (int i = deme * size; i < (deme + 1) * size; ++i) {
    const Program& p = s.population[static_cast<std::size_t>(i)];
    for (int m = 0; m < p.mask_count; ++m)
      out.insert(std::string(reinterpret_cast<const char*>(p.masks[m].coef),
                             static_cast<std::size_t>(p.masks[m].side) * p.masks[m].side));
  }
  return out;
}

TEST(Evolver, DemesEvolveApartAndMigrantsCarryTheirBestAround) {
  EvolutionConfig c;
  Error err;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  c.population = 40;
  c.demes = 2;
  c.migrants = 0;
  const int n = c.deme_size();
  TextEvaluator ev;
  Evolver apart(c, ev);
  EvolutionState s;
  apart.initialise(s);
  ASSERT_EQ(s.population.size(), 40u);
  const std::set<std::string> first[2] = {deme_masks(s, 0, n), deme_masks(s, 1, n)};
  ASSERT_FALSE(first[0].empty());
  ASSERT_FALSE(first[1].empty());
  // Where the population's best is: in both demes every generation with
  // migration, in one alone at some generation without.
  const auto best_in_both = [&](const EvolutionState& e) {
    const std::string top = format_expression(e.population[static_cast<std::size_t>(best_of_population(c, e, 1)[0])]);
    int in[2] = {};
    for (int i = 0; i < 2 * n; ++i) in[i / n] += format_expression(e.population[static_cast<std::size_t>(i)]) == top;
    return in[0] > 0 && in[1] > 0;
  };
  bool apart_once = false;
  for (int g = 1; g <= 4; ++g) {
    apart.next_generation(s);
    apart_once = apart_once || !best_in_both(s);
  }
  EXPECT_TRUE(apart_once);
  for (int d = 0; d < 2; ++d) {
    for (int i = d * n + 1; i < (d + 1) * n; ++i)
      EXPECT_GE(s.fitness[static_cast<std::size_t>(i - 1)], s.fitness[static_cast<std::size_t>(i)]) << "deme sorted";
    for (const std::string& m : deme_masks(s, d, n)) EXPECT_EQ(first[1 - d].count(m), 0u) << "deme " << d;
  }
  const int best = best_of_population(c, s, 1).front();
  EXPECT_DOUBLE_EQ(s.stats.back().best, s.fitness[static_cast<std::size_t>(best)]);
  for (double f : s.fitness) EXPECT_LE(f, s.stats.back().best);

  c.migrants = 1;
  c.migration_interval = 1;
  Evolver ring(c, ev);
  EvolutionState r;
  ring.initialise(r);
  EvolutionState resumed;
  for (int g = 1; g <= 4; ++g) {
    ring.next_generation(r);
    EXPECT_TRUE(best_in_both(r)) << "generation " << g;
    if (g == 2) {  // a checkpoint holds the demes in their slots: a resumed run goes on the same
      ASSERT_NO_FATAL_FAILURE(through_checkpoint(r, ::testing::TempDir() + "/korevo-demes-test", resumed));
    }
  }
  Evolver again(c, ev);
  for (int g = 3; g <= 4; ++g) again.next_generation(resumed);
  ASSERT_EQ(resumed.population.size(), r.population.size());
  for (std::size_t i = 0; i < r.population.size(); ++i)
    EXPECT_EQ(format_expression(resumed.population[i]), format_expression(r.population[i])) << i;
  EXPECT_EQ(resumed.fitness, r.fitness);

  const char* head = "format = \"korevo-evolution 1\"\n[evolution]\npopulation = 10\n";
  EvolutionConfig bad;
  EXPECT_FALSE(parse_evolution_config(std::string(head) + "demes = 3\n", "bad.toml", bad, err));
  EXPECT_NE(err.to_string().find("evolution.demes: must be in [1, 64] and divide the population"), std::string::npos)
      << err.to_string();
  EXPECT_FALSE(parse_evolution_config(std::string(head) + "demes = 2\nmigrants = 5\n", "bad.toml", bad, err));
  EXPECT_NE(err.to_string().find("evolution.migrants: must be in [0, deme size - 1 = 4] (it is 5)"), std::string::npos)
      << err.to_string();
  EXPECT_FALSE(parse_evolution_config(std::string(head) + "demes = 4\n", "bad.toml", bad, err));
  EXPECT_TRUE(parse_evolution_config(std::string(head) + "demes = 5\nmigrants = 1\n", "good.toml", bad, err))
      << err.to_string();
}

// Restarts: the first attempt is the run without them; generation
// restart_after + 1 is a new generation 0 (drawn, not bred: no program of
// the settled population goes on), the stages and the search curriculum
// begin again, the hall of fame keeps every attempt's bests and the settled
// population's validation candidates, and a run resumed at the restart goes
// on the same.
TEST(Evolver, ARestartDrawsANewPopulationAndTheHallKeepsEveryAttempts) {
  EvolutionConfig plain;
  ASSERT_NO_FATAL_FAILURE(load_tiny(plain));
  plain.hall_of_fame = 1;
  plain.validation_lines = 2;
  plain.validation_candidates = 3;
  plain.search_from = 1;
  EvolutionConfig c = plain;
  c.restart_after = 2;
  TextEvaluator plain_ev, ev;
  Evolver one(plain, plain_ev), restarting(c, ev);
  EvolutionState p, s, resumed;
  one.initialise(p);
  restarting.initialise(s);
  for (int g = 1; g <= 5; ++g) {
    const EvolutionState settled = s;
    one.next_generation(p);
    restarting.next_generation(s);
    if (g <= 2) {
      ASSERT_EQ(s.population.size(), p.population.size());
      for (std::size_t i = 0; i < s.population.size(); ++i)
        EXPECT_EQ(format_expression(s.population[i]), format_expression(p.population[i])) << g << " " << i;
    }
    if (g == 3) {
      EXPECT_EQ(attempt_of(c, g), 1);
      EXPECT_EQ(attempt_generation(c, g), 0);
      EXPECT_EQ(s.stats.back().evaluations, static_cast<long>(c.population)) << "drawn, no children bred";
      EXPECT_GT(p.stats.back().evaluations, static_cast<long>(c.population));
      std::set<std::string> before;
      for (const Program& q : settled.population) before.insert(format_expression(q));
      for (const Program& q : s.population) EXPECT_EQ(before.count(format_expression(q)), 0u) << format_expression(q);
      // The settled population's validation candidates are candidates still.
      std::set<std::string> hall;
      for (const HallOfFameEntry& e : s.hall_of_fame) hall.insert(format_expression(e.program));
      for (const int i : best_of_population(c, settled, c.validation_candidates))
        EXPECT_EQ(hall.count(format_expression(settled.population[static_cast<std::size_t>(i)])), 1u) << i;
      ASSERT_NO_FATAL_FAILURE(through_checkpoint(s, ::testing::TempDir() + "/korevo-restart-test", resumed));
    }
  }
  const std::vector<std::string> stages{"gray", "black", "black+fog", "gray", "black", "black+fog"};
  for (int g = 0; g <= 5; ++g) {
    EXPECT_EQ(s.stats[static_cast<std::size_t>(g)].stage, stages[static_cast<std::size_t>(g)]) << g;
    EXPECT_EQ(run_scenario(c, g, c.runs - 1), g % 3 == 0 ? c.world.scenario : desktop::ScenarioKind::Search) << g;
  }
  EXPECT_EQ(p.stats[3].stage, "black+fog");
  long evaluations = 0;
  for (const GenerationStats& g : s.stats) evaluations += g.evaluations;
  EXPECT_EQ(s.evaluations, evaluations) << "a restart's draws are counted with the rest";
  bool first = false, second = false;
  for (const HallOfFameEntry& e : s.hall_of_fame) (e.generation <= 2 ? first : second) = true;
  EXPECT_TRUE(first && second) << "the hall keeps both attempts' bests";

  Evolver again(c, ev);
  for (int g = 4; g <= 5; ++g) again.next_generation(resumed);
  ASSERT_EQ(resumed.population.size(), s.population.size());
  for (std::size_t i = 0; i < s.population.size(); ++i)
    EXPECT_EQ(format_expression(resumed.population[i]), format_expression(s.population[i])) << i;
  EXPECT_EQ(resumed.fitness, s.fitness);

  EvolutionConfig bad;
  Error err;
  EXPECT_FALSE(parse_evolution_config("format = \"korevo-evolution 1\"\n[evolution]\nrestart_after = -1\n", "bad.toml",
                                      bad, err));
  EXPECT_NE(err.to_string().find("evolution.restart_after: must be in [0, 100000] (it is -1)"), std::string::npos)
      << err.to_string();
}

// The run's best: the best validation candidate, unless the acceptance
// test (the behavioural probe, in korevo evolve) refuses it, when the next
// best it accepts wins; if it accepts none, the best, flagged.
TEST(Evolver, TheBestIsTheBestCandidateTheProbeAccepts) {
  EvolutionConfig c;
  Error err;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  c.validation_lines = 2;
  c.validation_candidates = 5;
  TextEvaluator ev;
  Evolver evolver(c, ev);
  EvolutionState s;
  evolver.initialise(s);
  auto score_of = [](const Program& p) {
    return static_cast<double>(std::hash<std::string>{}(format_expression(p)) % 1000) / 1000.0;
  };
  // pick_best gives the best's row of the candidates' table: its slot in the population.
  const auto slot = [&](int row) { return evolver.last_validation()[static_cast<std::size_t>(row)].individual; };
  double plain = -1;
  const int first = slot(evolver.pick_best(s, &plain));
  for (int i = 0; i < c.validation_candidates; ++i)
    EXPECT_GE(plain, score_of(s.population[static_cast<std::size_t>(i)]));
  EXPECT_DOUBLE_EQ(plain, score_of(s.population[static_cast<std::size_t>(first)]));

  const std::string refused = format_expression(s.population[static_cast<std::size_t>(first)]);
  bool accepted = false;
  double second_score = -1;
  const int second = slot(evolver.pick_best(
      s, &second_score, [&](const Program& p) { return format_expression(p) != refused; }, &accepted));
  EXPECT_TRUE(accepted);
  EXPECT_NE(format_expression(s.population[static_cast<std::size_t>(second)]), refused);
  EXPECT_LE(second_score, plain);
  for (int i = 0; i < c.validation_candidates; ++i) {
    const Program& p = s.population[static_cast<std::size_t>(i)];
    if (format_expression(p) != refused) {
      EXPECT_GE(second_score, score_of(p));
    }
  }
  double none_score = -1;
  EXPECT_EQ(slot(evolver.pick_best(
                s, &none_score, [](const Program&) { return false; }, &accepted)),
            first);
  EXPECT_FALSE(accepted);
  EXPECT_DOUBLE_EQ(none_score, plain);
}

// Validation scores by program: `favourite` 0.9, every other 0.2.
class FavouriteEvaluator final : public Evaluator {
 public:
  explicit FavouriteEvaluator(std::string favourite) : favourite_(std::move(favourite)) {}
  void evaluate(const std::vector<const Program*>& programs, int, std::vector<Evaluation>& out) override {
    out.clear();
    for (const Program* p : programs) {
      const double f = format_expression(*p) == favourite_ ? 0.9 : 0.2;
      out.push_back({f, f, {f, f}, {}});
    }
  }
  std::string describe() const override { return "favourite"; }

 private:
  std::string favourite_;
};

// The hall of fame: each generation's best, each program once, kept through
// a checkpoint; validated beside the final candidates, an earlier
// generation's best that the population lost can be the run's best.
TEST(Evolver, TheHallOfFameKeepsEachGenerationsBestAndCanGiveTheRunsBest) {
  EvolutionConfig c;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  c.hall_of_fame = 1;
  c.validation_lines = 2;
  c.validation_candidates = 2;
  TextEvaluator ev;
  Evolver evolver(c, ev);
  EvolutionState s;
  evolver.initialise(s);
  ASSERT_EQ(s.hall_of_fame.size(), 1u);
  for (int g = 1; g <= 4; ++g) {
    evolver.next_generation(s);
    const std::string best = format_expression(s.population[static_cast<std::size_t>(best_of_population(c, s, 1)[0])]);
    std::set<std::string> texts;
    int last_generation = -1;
    for (const HallOfFameEntry& e : s.hall_of_fame) {
      texts.insert(format_expression(e.program));
      EXPECT_GT(e.generation, last_generation) << "one entry a generation at most, oldest first";
      last_generation = e.generation;
      EXPECT_EQ(e.fitness, static_cast<double>(std::hash<std::string>{}(format_expression(e.program)) % 1000) / 1000.0);
    }
    EXPECT_EQ(texts.size(), s.hall_of_fame.size()) << "a program entered twice";
    EXPECT_TRUE(texts.count(best)) << "generation " << g << "'s best is not in the hall";
  }

  // Through a checkpoint, entry for entry.
  const std::string dir = ::testing::TempDir() + "/korevo-hall-test";
  EvolutionState back;
  ASSERT_NO_FATAL_FAILURE(through_checkpoint(s, dir, back));
  CheckpointMeta back_meta;
  Error err;
  ASSERT_EQ(back.hall_of_fame.size(), s.hall_of_fame.size());
  for (std::size_t k = 0; k < s.hall_of_fame.size(); ++k) {
    EXPECT_EQ(format_expression(back.hall_of_fame[k].program), format_expression(s.hall_of_fame[k].program));
    EXPECT_EQ(back.hall_of_fame[k].generation, s.hall_of_fame[k].generation);
    EXPECT_EQ(back.hall_of_fame[k].fitness, s.hall_of_fame[k].fitness);
  }

  // A program the population no longer holds, and the validation lines favour, wins.
  EvolutionState lost = s;
  Program favourite;
  ASSERT_TRUE(parse_expression("(ROOT (MUL -5 (CoGH IMAGE)) 0.3)", favourite, err)) << err.to_string();
  lost.hall_of_fame.insert(lost.hall_of_fame.begin(), HallOfFameEntry{favourite, 0, 0.01, 0.01});
  FavouriteEvaluator validation(format_expression(favourite));
  Evolver picker(c, validation);
  double score = -1;
  const auto& rows = picker.last_validation();
  const int row = picker.pick_best(lost, &score);
  std::set<std::string> candidates;  // the population's two best, then the hall's others
  for (const int i : best_of_population(c, lost, c.validation_candidates))
    candidates.insert(format_expression(lost.population[static_cast<std::size_t>(i)]));
  for (const HallOfFameEntry& e : lost.hall_of_fame) candidates.insert(format_expression(e.program));
  EXPECT_EQ(rows.size(), candidates.size()) << "a program validated twice";
  EXPECT_GT(rows.size(), static_cast<std::size_t>(c.validation_candidates) + 1);
  EXPECT_EQ(rows[static_cast<std::size_t>(row)].individual, -1);
  EXPECT_EQ(rows[static_cast<std::size_t>(row)].hall, 0);
  EXPECT_DOUBLE_EQ(score, 0.9);
  const HallOfFameEntry picked = Evolver::candidate(lost, rows[static_cast<std::size_t>(row)]);
  EXPECT_EQ(format_expression(picked.program), format_expression(favourite));
  EXPECT_EQ(picked.generation, 0);
  // Without the hall of fame the same pick is among the population alone.
  EvolutionState none = lost;
  none.hall_of_fame.clear();
  EXPECT_GE(rows[static_cast<std::size_t>(picker.pick_best(none, &score))].individual, 0);
  EXPECT_DOUBLE_EQ(score, 0.2);

  // A bad entry in a checkpoint (its checksum made good) is refused with its place named.
  std::string text;
  ASSERT_TRUE(files::read_file_bounded(dir + "/" + kCheckpointFile, std::size_t{1} << 30, "a checkpoint", text, err));
  for (const auto& [key, value] : {std::pair<std::string, nlohmann::json>{"program", "(ROOT (BAD 1) 2)"},
                                   std::pair<std::string, nlohmann::json>{"generation", 99}}) {
    nlohmann::json body = nlohmann::json::parse(text);
    body.erase("checksum");
    body["hall_of_fame"][1][key] = value;
    body["checksum"] = config::hash_hex(body.dump());
    EvolutionState refused;
    EXPECT_FALSE(parse_checkpoint(body.dump(), "c.json", refused, back_meta, err)) << key;
    EXPECT_NE(err.to_string().find("c.json: hall_of_fame[1]: "), std::string::npos) << err.to_string();
  }
}

// A pick runs only programs no earlier pick validated (the adaptive budget
// picks after every generation it adds, the hall of fame's programs each
// time): the same table as a fresh Evolver's, for less work.
TEST(Evolver, APickValidatesOnlyTheProgramsNoEarlierPickHad) {
  EvolutionConfig c;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  c.validation_lines = 3;
  c.validation_candidates = 4;
  c.validate_every_stage = true;
  c.hall_of_fame = 1;
  TextEvaluator ev;
  Evolver evolver(c, ev);
  EvolutionState s;
  evolver.initialise(s);
  std::set<std::string> validated;
  const auto pick = [&] {
    const std::size_t before = ev.asked.size();
    evolver.pick_best(s);
    std::set<std::string> now;
    for (const auto& r : evolver.last_validation()) now.insert(format_expression(Evolver::candidate(s, r).program));
    std::set<std::string> fresh;
    for (const std::string& t : now)
      if (!validated.count(t)) fresh.insert(t);
    EXPECT_EQ(ev.asked.size() - before, fresh.size()) << "generation " << s.generation;
    EXPECT_EQ(evolver.last_validated(), static_cast<long>(fresh.size()));
    for (std::size_t k = before; k < ev.asked.size(); ++k) EXPECT_TRUE(fresh.count(ev.asked[k])) << ev.asked[k];
    validated.insert(now.begin(), now.end());
  };
  pick();
  EXPECT_EQ(evolver.last_validated(), c.validation_candidates);
  pick();  // the same state again: nothing new
  EXPECT_EQ(evolver.last_validated(), 0);
  for (int g = 1; g <= 4; ++g) {
    evolver.next_generation(s);
    pick();
  }
  // A fresh Evolver, validating everything, gives the same table.
  TextEvaluator fresh_ev;
  Evolver fresh(c, fresh_ev);
  const int row = fresh.pick_best(s);
  EXPECT_EQ(fresh.last_validated(), static_cast<long>(fresh.last_validation().size()));
  ASSERT_EQ(fresh.last_validation().size(), evolver.last_validation().size());
  EXPECT_EQ(row, evolver.pick_best(s));
  for (std::size_t k = 0; k < fresh.last_validation().size(); ++k) {
    const auto &a = fresh.last_validation()[k], &b = evolver.last_validation()[k];
    EXPECT_EQ(a.individual, b.individual) << k;
    EXPECT_EQ(a.hall, b.hall) << k;
    EXPECT_EQ(a.mean, b.mean) << k;
  }
  // Where the validation lines' stages follow the generation, a pick in
  // another generation runs its candidates again.
  c.validate_every_stage = false;
  evolver.pick_best(s);
  EXPECT_EQ(evolver.last_validated(), static_cast<long>(evolver.last_validation().size()));
}

// tests/evolve/tiny.toml with `runs` runs, `validation_lines` validation
// lines and every run in its generation's stage, and its robot.
void load_tiny(int runs, int validation_lines, EvolutionConfig& c, config::RobotSetup& setup) {
  Error err;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  c.runs = runs;
  c.validation_lines = validation_lines;
  c.keep_earlier = false;  // tiny.toml keeps them
  ASSERT_TRUE(config::load_setup(c.robot, c.profile, setup, err)) << err.to_string();
}

// Parses a configuration of one [evaluation] key.
bool parse_evaluation(const std::string& body, EvolutionConfig& c, Error& err) {
  return parse_evolution_config("format = \"korevo-evolution 1\"\n[evaluation]\n" + body, "v.toml", c, err);
}

// Validation shares by the candidate's place in the batch, line k in stage
// k mod 3: the first a specialist (all of gray and fog, none of black), the
// second a generalist (0.6 in every stage), the rest weak.
class StageEvaluator final : public Evaluator {
 public:
  void evaluate(const std::vector<const Program*>& programs, int, std::vector<Evaluation>& out) override {
    out.clear();
    for (std::size_t i = 0; i < programs.size(); ++i) {
      Evaluation e;
      for (int k = 0; k < 6; ++k) e.cases.push_back(i == 0 ? (k % 3 == 1 ? 0.0 : 1.0) : i == 1 ? 0.6 : 0.1);
      for (const double v : e.cases) e.fitness += v / 6;
      out.push_back(e);
    }
  }
  std::string describe() const override { return "stages"; }
};

// The candidates' table (validation.csv): best first by the mean, each
// stage's share beside it, and the probe's answer where it was asked.
TEST(Evolver, TheValidationTableGivesEachCandidatesStagesAndTheProbesAnswers) {
  EvolutionConfig c;
  ASSERT_NO_FATAL_FAILURE(load_tiny(c));
  c.validation_lines = 6;
  c.validation_candidates = 4;
  c.validate_every_stage = true;
  StageEvaluator ev;
  Evolver evolver(c, ev);
  EvolutionState s;
  TextEvaluator text;
  Evolver(c, text).initialise(s);
  const std::string specialist = format_expression(s.population[0]);
  bool accepted = false;
  double score = -1;
  const int row = evolver.pick_best(
      s, &score, [&](const Program& p) { return format_expression(p) != specialist; }, &accepted);
  EXPECT_EQ(row, 1);
  EXPECT_EQ(evolver.last_validation()[1].individual, 1);
  EXPECT_TRUE(accepted);
  EXPECT_NEAR(score, 0.6, 1e-12);
  const auto& rows = evolver.last_validation();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].individual, 0);
  EXPECT_EQ(rows[1].individual, 1);
  EXPECT_EQ(rows[2].individual, 2);  // a tie keeps the population's order
  EXPECT_EQ(rows[3].individual, 3);
  EXPECT_NEAR(rows[0].mean, 4.0 / 6, 1e-12);
  EXPECT_NEAR(rows[0].stage[0], 1.0, 1e-12);
  EXPECT_NEAR(rows[0].stage[1], 0.0, 1e-12);
  EXPECT_NEAR(rows[0].stage[2], 1.0, 1e-12);
  for (int t = 0; t < 3; ++t) EXPECT_NEAR(rows[1].stage[t], 0.6, 1e-12);
  EXPECT_EQ(rows[0].probe, -1);
  EXPECT_EQ(rows[1].probe, 1);
  EXPECT_EQ(rows[2].probe, 0);
  // Validated in the newest stage alone, every line is in it.
  c.validate_every_stage = false;
  evolver.pick_best(s);
  const int newest = static_cast<int>(run_stage(c, s.generation, 0));
  for (int t = 0; t < 3; ++t)
    EXPECT_NEAR(evolver.last_validation()[0].stage[t], t == newest ? 4.0 / 6 : -1.0, 1e-12) << "stage " << t;
}

// A run that has visited every segment ends there (the complete-runs lever):
// on short lines that the reference controller covers in a few seconds its
// runs end early, and every run's score is what the full 20 s give.
TEST(Worker, CompleteRunsStopWithTheScoresOfFullRuns) {
  EvolutionConfig c;
  config::RobotSetup setup;
  ASSERT_NO_FATAL_FAILURE(load_tiny(4, 0, c, setup));
  c.simulation.seconds = 20;
  c.world.segments = 20;
  c.world.line_walk_control_points = 4;  // lines of about 1.5 m
  c.world.line_step_min_m = 0.4;
  c.world.line_step_max_m = 0.5;
  Program reference;
  Error err;
  ASSERT_TRUE(files::load_program_file(KOREVO_SOURCE_DIR "/examples/reference-line-follower.kvp", reference, err))
      << err.to_string();
  const GenerationWork work = make_generation_work(c, setup, 2);
  EvaluationLevers off;
  off.complete_runs_stop = false;
  Worker stopping(c, setup), full(c, setup, off);
  const Evaluation a = stopping.evaluate(reference, work), b = full.evaluate(reference, work);
  ASSERT_TRUE(a.failure.empty()) << a.failure;
  EXPECT_GT(a.fitness, 0.5) << "the reference follows these lines";
  EXPECT_GT(stopping.runs_stopped_complete(), 0) << "no run was complete: the test shows nothing";
  EXPECT_EQ(full.runs_stopped_complete(), 0);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.visited, b.visited);
  EXPECT_EQ(a.cases, b.cases);
  // With the time near the line in the fitness, the rest of a run counts: no stop.
  c.fitness.near = 0.5;
  Worker weighted(c, setup);
  weighted.evaluate(reference, work);
  EXPECT_EQ(weighted.runs_stopped_complete(), 0);
}

// With stages.keep_earlier a generation's runs, and its validation lines,
// meet every stage met so far on the same lines as without it: only the
// view changes, run by run.
TEST(GenerationWork, KeepingTheEarlierStagesGivesEachRunItsStageOnTheSameLines) {
  EvolutionConfig c;
  config::RobotSetup setup;
  ASSERT_NO_FATAL_FAILURE(load_tiny(4, 3, c, setup));  // first the paper's
  const GenerationWork paper = make_generation_work(c, setup, 2);
  c.keep_earlier = true;
  const GenerationWork kept = make_generation_work(c, setup, 2);
  const desktop::Stage fog = desktop::Stage::BlackFog, black = desktop::Stage::Black, gray = desktop::Stage::Gray;
  const desktop::Stage expected[] = {fog, black, gray, fog};
  ASSERT_EQ(kept.twins.size(), 4u);
  ASSERT_EQ(kept.scenarios.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(paper.twins[k].stage(), fog);
    EXPECT_EQ(kept.twins[k].stage(), expected[k]) << "run " << k;
    EXPECT_EQ(kept.scenarios[k].seed, paper.scenarios[k].seed);
    EXPECT_EQ(kept.scenarios[k].start.x, paper.scenarios[k].start.x);
  }
  EXPECT_EQ(kept.shared_cameras.size(), 4u);
  const GenerationWork validation = make_generation_work(c, setup, validation_generation(2));
  ASSERT_EQ(validation.twins.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(validation.twins[k].stage(), expected[k]) << "validation line " << k;
}

TEST(GenerationWork, ValidatingInEveryStageGivesTheValidationLinesEachStageInTurnAndLeavesTheRunsAlone) {
  EvolutionConfig c;
  config::RobotSetup setup;
  ASSERT_NO_FATAL_FAILURE(load_tiny(3, 5, c, setup));
  Error err;
  const GenerationWork newest = make_generation_work(c, setup, validation_generation(2));
  c.validate_every_stage = true;
  const GenerationWork every = make_generation_work(c, setup, validation_generation(2));
  const GenerationWork runs = make_generation_work(c, setup, 2);
  const desktop::Stage fog = desktop::Stage::BlackFog, black = desktop::Stage::Black, gray = desktop::Stage::Gray;
  const desktop::Stage expected[] = {gray, black, fog, gray, black};
  ASSERT_EQ(every.twins.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(newest.twins[k].stage(), fog) << "validation line " << k;
    EXPECT_EQ(every.twins[k].stage(), expected[k]) << "validation line " << k;
    EXPECT_EQ(every.scenarios[k].seed, newest.scenarios[k].seed);  // the same lines, another view
    EXPECT_EQ(every.twins[k].view().fog, expected[k] == fog);
  }
  for (const desktop::Twin& t : runs.twins) EXPECT_EQ(t.stage(), fog) << "the training runs keep their stage";
  // The key is read, and a wrong value named.
  EvolutionConfig d;
  ASSERT_TRUE(parse_evaluation("validation_stages = \"every\"\n", d, err)) << err.to_string();
  EXPECT_TRUE(d.validate_every_stage);
  EXPECT_FALSE(parse_evaluation("validation_stages = \"all\"\n", d, err));
  EXPECT_NE(err.to_string().find("evaluation.validation_stages"), std::string::npos) << err.to_string();
}

// validation_noise = "both": in each stage every second validation line
// without the noise envelope, on the same lines; the training runs keep it.
TEST(GenerationWork, ValidatingWithoutNoiseLeavesHalfTheLinesOfEachStageClean) {
  EvolutionConfig c;
  config::RobotSetup setup;
  ASSERT_NO_FATAL_FAILURE(load_tiny(3, 12, c, setup));
  c.validate_every_stage = true;
  c.simulation.noise.enabled = true;
  const GenerationWork noisy = make_generation_work(c, setup, validation_generation(2));
  c.validate_without_noise = true;
  const GenerationWork both = make_generation_work(c, setup, validation_generation(2));
  const GenerationWork runs = make_generation_work(c, setup, 2);
  ASSERT_EQ(both.twins.size(), 12u);
  int clean[3] = {};
  for (std::size_t k = 0; k < 12; ++k) {
    EXPECT_TRUE(noisy.twins[k].simulation_config().noise.enabled) << "validation line " << k;
    const bool expect_clean = (k / 3) % 2 == 1;
    EXPECT_EQ(both.twins[k].simulation_config().noise.enabled, !expect_clean) << "validation line " << k;
    EXPECT_EQ(both.twins[k].stage(), noisy.twins[k].stage());
    EXPECT_EQ(both.scenarios[k].seed, noisy.scenarios[k].seed);
    clean[static_cast<int>(both.twins[k].stage())] += expect_clean;
  }
  EXPECT_EQ(clean[0], 2);
  EXPECT_EQ(clean[1], 2);
  EXPECT_EQ(clean[2], 2);
  for (const desktop::Twin& t : runs.twins) EXPECT_TRUE(t.simulation_config().noise.enabled) << "training runs";
  EvolutionConfig d;
  Error err;
  ASSERT_TRUE(parse_evaluation("validation_noise = \"both\"\n", d, err)) << err.to_string();
  EXPECT_TRUE(d.validate_without_noise);
  EXPECT_FALSE(parse_evaluation("validation_noise = \"off\"\n", d, err));
  EXPECT_NE(err.to_string().find("evaluation.validation_noise"), std::string::npos) << err.to_string();
}

}  // namespace
}  // namespace korevo::evolve

namespace korevo::evolve {
namespace {

// A checkpoint that could not be resumed from is never written: a
// non-finite fitness is refused, and the last checkpoint stays as it was.
TEST(Checkpoint, ANonFiniteFitnessIsRefusedAndTheLastCheckpointKept) {
  const std::string dir = ::testing::TempDir() + "/korevo-checkpoint-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  EvolutionState s;
  Program p;
  Error le;
  ASSERT_TRUE(parse_expression("(ROOT (CoGH IMAGE) 0.1)", p, le));
  s.generation = 0;
  s.population = {p, p};
  s.fitness = {0.5, 0.25};
  s.visited = {0.5, 0.25};
  s.cases = {{0.5}, {0.25}};
  GenerationStats g;
  g.stage = "gray";
  s.stats = {g};
  CheckpointMeta meta;
  meta.config_text = "format = \"korevo-evolution 1\"\n";
  meta.config_name = "c.toml";
  Error err;
  ASSERT_TRUE(save_checkpoint(dir, s, meta, err)) << err.to_string();
  EvolutionState back;
  CheckpointMeta back_meta;
  ASSERT_TRUE(load_checkpoint(dir + "/" + kCheckpointFile, back, back_meta, err)) << err.to_string();
  EXPECT_EQ(back.fitness, s.fitness);

  EvolutionState bad = s;
  bad.generation = 1;
  bad.stats.push_back(g);
  bad.fitness[1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(save_checkpoint(dir, bad, meta, err));
  EXPECT_NE(err.to_string().find("individual 1 has a non-finite fitness"), std::string::npos) << err.to_string();
  bad.fitness[1] = 0.25;
  bad.cases[0][0] = std::nan("");
  EXPECT_FALSE(save_checkpoint(dir, bad, meta, err));
  ASSERT_TRUE(load_checkpoint(dir + "/" + kCheckpointFile, back, back_meta, err)) << err.to_string();
  EXPECT_EQ(back.generation, 0);  // the first one, untouched
  // What the reader would refuse is not written either.
  EvolutionState inconsistent = s;
  inconsistent.generation = 3;
  EXPECT_FALSE(save_checkpoint(dir, inconsistent, meta, err));
  EXPECT_NE(err.to_string().find("would not read back"), std::string::npos) << err.to_string();
  ASSERT_TRUE(load_checkpoint(dir + "/" + kCheckpointFile, back, back_meta, err)) << err.to_string();
  EXPECT_EQ(back.generation, 0);
  std::filesystem::remove_all(dir);
}

TEST(Progress, TheTimeLeftFollowsTheRecentGenerationsAndTheirGrowth) {
  std::vector<GenerationStats> stats;
  EXPECT_EQ(seconds_left(stats, 10), 0.0);
  stats.push_back({});
  stats.back().wall_s = 4;  // generation 0 only: its time is the guess
  EXPECT_DOUBLE_EQ(seconds_left(stats, 10), 40.0);
  // Generations 1-2 took 10 s, 3-5 took 100 s: the last three (centred on
  // generation 4) say 100 s at generation 4, 100 * (g + 20) / 24 at g.
  for (int g = 1; g <= 5; ++g) {
    stats.push_back({});
    stats.back().generation = g;
    stats.back().wall_s = g <= 2 ? 10 : 100;
  }
  EXPECT_NEAR(seconds_left(stats, 10), 100.0 / 24 * (26 + 27 + 28 + 29 + 30), 1e-9);
  EXPECT_GT(seconds_left(stats, 10), 500.0);  // more than a flat 100 s a generation
  EXPECT_DOUBLE_EQ(seconds_left(stats, 5), 0.0);
}

TEST(Progress, TheFinalValidationAndAssessmentAreCounted) {
  EvolutionConfig c;
  c.runs = 6;
  c.validation_lines = 30;
  c.validation_candidates = 10;
  GenerationStats last;
  last.evaluations = 400;
  last.wall_s = 96;  // 0.04 s a run
  // (10 + 1) x 30 validation runs, 30 x 2 x 7 assessment runs, 3 paths.
  EXPECT_NEAR(final_seconds(last, c, 30), 0.04 * (330 + 420 + 3), 1e-9);
  EXPECT_NEAR(final_seconds(last, c, 0), 0.04 * (330 + 3), 1e-9);
  c.validation_lines = 0;
  EXPECT_NEAR(final_seconds(last, c, 0), 0.04 * 3, 1e-9);
  last.evaluations = 0;
  EXPECT_EQ(final_seconds(last, c, 30), 0.0);
}

}  // namespace
}  // namespace korevo::evolve
