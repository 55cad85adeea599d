// Property tests over thousands of random trees: every operator's offspring
// is well typed and within the limits, the operators do what they say, the
// operator probabilities hold, and decimation keeps the best.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "korevo/core/program_text.hpp"
#include "korevo/evolve/breeding.hpp"

namespace korevo::evolve {
namespace {

std::vector<Program> random_population(std::uint64_t seed, int n, int max_depth = 5) {
  Rng rng(seed);
  GeneratorConfig g;
  g.max_depth = max_depth;
  std::vector<Program> out(static_cast<std::size_t>(n));
  for (Program& p : out) EXPECT_TRUE(ramped_program(rng, g, p));
  return out;
}

// Depth and nodes are limits the operators respect by construction: the
// only refusal check_program may give is the matrix temporaries'.
void expect_structurally_within(const Program& p, const OperatorConfig& cfg) {
  ProgramShape shape;
  const ProgramCheck c = check_program(p, &shape);
  ASSERT_LE(p.count, kMaxNodes);
  if (!c.ok) {
    ASSERT_NE(std::string(c.reason).find("matrix"), std::string::npos) << c.reason << ": " << format_expression(p);
  } else {
    ASSERT_LE(shape.depth, cfg.max_depth);
  }
}

TEST(Operators, SpliceReplacesASubtreeAndKeepsSizesConsistent) {
  Program a, b, out;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT (ADD 1 2) (CoGH (CONV IMAGE [1 2 3 4 5 6 7 8 9])))", a, err));
  ASSERT_TRUE(parse_expression("(ROOT (MMEAN (CONV IMAGE [0 0 0 0 1 0 0 0 0])) 3)", b, err));
  ASSERT_TRUE(splice(a, 1, b, 1, out));  // (ADD 1 2) <- (MMEAN (CONV ...))
  EXPECT_EQ(format_expression(out),
            "(ROOT (MMEAN (CONV IMAGE [0 0 0 0 1 0 0 0 0])) (CoGH (CONV IMAGE [1 2 3 4 5 6 7 8 9])))");
  EXPECT_TRUE(check_program(out).ok);
  EXPECT_EQ(out.mask_count, 2);
}

TEST(Operators, EveryOffspringOfThousandsOfTreesIsWithinTheLimits) {
  const OperatorConfig cfg;
  // Deep parents too, so that the depth limit binds.
  std::vector<Program> pop = random_population(1, 300, 5);
  const std::vector<Program> deep = random_population(2, 100, 12);
  pop.insert(pop.end(), deep.begin(), deep.end());
  Rng rng(3);
  Program a, b;
  int applied[5] = {};
  for (int k = 0; k < 4000; ++k) {
    const Program& p = pop[rng.below(static_cast<std::uint32_t>(pop.size()))];
    const Program& q = pop[rng.below(static_cast<std::uint32_t>(pop.size()))];
    if (crossover(rng, cfg, p, q, a, b)) {
      ++applied[0];
      expect_structurally_within(a, cfg);
      expect_structurally_within(b, cfg);
      EXPECT_EQ(a.count + b.count, p.count + q.count);  // subtrees were exchanged
    }
    if (standard_mutation(rng, cfg, p, a)) ++applied[1], expect_structurally_within(a, cfg);
    if (shrink_mutation(rng, cfg, p, a)) {
      ++applied[2];
      expect_structurally_within(a, cfg);
      EXPECT_LT(a.count, p.count);
    }
    if (swap_mutation(rng, cfg, p, a)) {
      ++applied[3];
      expect_structurally_within(a, cfg);
      EXPECT_EQ(a.count, p.count);
      int changed = 0;
      for (int i = 0; i < p.count; ++i) changed += a.nodes[i].sig != p.nodes[i].sig;
      EXPECT_EQ(changed, 1);
    }
    if (ephemeral_mutation(rng, cfg, p, a)) {
      ++applied[4];
      expect_structurally_within(a, cfg);
      EXPECT_EQ(a.count, p.count);
    }
    if (HasFatalFailure()) return;
  }
  for (int v = 0; v < 5; ++v) EXPECT_GT(applied[v], 1000) << variation_name(static_cast<Variation>(v));
}

TEST(Operators, DepthLimitHoldsWhenItBinds) {
  OperatorConfig cfg;
  cfg.max_depth = 8;
  const std::vector<Program> pop = random_population(4, 200, 7);
  Rng rng(5);
  Program a, b;
  for (int k = 0; k < 3000; ++k) {
    const Program& p = pop[rng.below(200)];
    const Program& q = pop[rng.below(200)];
    if (crossover(rng, cfg, p, q, a, b)) {
      ProgramShape sa, sb;
      check_program(a, &sa);
      check_program(b, &sb);
      ASSERT_LE(sa.depth, 8);
      ASSERT_LE(sb.depth, 8);
    }
    if (standard_mutation(rng, cfg, p, a)) {
      ProgramShape s;
      check_program(a, &s);
      ASSERT_LE(s.depth, 8);
    }
  }
}

TEST(Operators, CrossoverPointsFollowTheNinetyTenRule) {
  // a's scalar points: ADD (internal) and the leaves 1, 2, 3; b's: MUL and 4, 5, 6.
  Program a, b, ca, cb;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT (ADD 1 2) 3)", a, err));
  ASSERT_TRUE(parse_expression("(ROOT (MUL 4 5) 6)", b, err));
  const OperatorConfig cfg;
  Rng rng(7);
  int a_internal = 0, b_internal = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(crossover(rng, cfg, a, b, ca, cb));
    a_internal += ca.op(1) != Op::ADD;  // a's ADD went away: its point was internal
    bool has_mul = false;
    for (int i = 0; i < ca.count; ++i) has_mul |= ca.op(i) == Op::MUL;
    b_internal += has_mul;  // b's MUL came over: its point was internal
  }
  const double sd = std::sqrt(0.9 * 0.1 / n);
  EXPECT_NEAR(static_cast<double>(a_internal) / n, 0.9, 5 * sd);
  EXPECT_NEAR(static_cast<double>(b_internal) / n, 0.9, 5 * sd);
}

TEST(Breeding, OperatorProbabilitiesHold) {
  const BreedingConfig cfg;
  const std::vector<Program> parents = random_population(8, 100);
  std::vector<double> fitness(100);
  for (int i = 0; i < 100; ++i) fitness[i] = i / 100.0;
  Program child;
  int counts[kVariationCount] = {};
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    Rng rng = Rng::derive(9, static_cast<std::uint64_t>(k));
    const BreedResult r = breed(rng, cfg, parents, fitness, child);
    ++counts[static_cast<int>(r.variation)];
    ASSERT_TRUE(within_limits(child, cfg.operators));  // always, failed operators copy the parent
  }
  const double total =
      cfg.crossover + cfg.standard_mutation + cfg.shrink_mutation + cfg.swap_mutation + cfg.ephemeral_mutation;
  const double expected[kVariationCount] = {cfg.crossover / total, cfg.standard_mutation / total,
                                            cfg.shrink_mutation / total, cfg.swap_mutation / total,
                                            cfg.ephemeral_mutation / total};
  for (int v = 0; v < kVariationCount; ++v) {
    const double share = static_cast<double>(counts[v]) / n;
    const double sd = std::sqrt(expected[v] * (1 - expected[v]) / n);
    EXPECT_NEAR(share, expected[v], 5 * sd) << variation_name(static_cast<Variation>(v));
  }
}

TEST(Breeding, TournamentFavoursTheFit) {
  BreedingConfig cfg;
  cfg.tournament_size = 2;
  const std::vector<Program> parents = random_population(10, 100);
  std::vector<double> fitness(100);
  for (int i = 0; i < 100; ++i) fitness[i] = i;
  Program child;
  double mean_parent = 0;
  for (int k = 0; k < 10000; ++k) {
    Rng rng = Rng::derive(11, static_cast<std::uint64_t>(k));
    mean_parent += breed(rng, cfg, parents, fitness, child).parent;
  }
  // Tournament of two over 0..99: the winner's expected index is 65.8.
  EXPECT_NEAR(mean_parent / 10000, 65.8, 1.5);
}

// The double tournament: the smaller of two contestants with probability
// D / 2, whatever their fitness; at D = 1 no size pressure.
TEST(Breeding, SizeTournamentFavoursTheSmaller) {
  const std::vector<Program> parents = random_population(12, 100);
  std::vector<double> fitness(100, 0.5);
  double mean_size = 0;
  for (const Program& p : parents) mean_size += p.count;
  mean_size /= 100;
  const auto mean_parent_size = [&](double d) {
    BreedingConfig cfg;
    cfg.tournament_size = 1;  // contestants uniformly: only size matters
    cfg.size_tournament = d;
    Program child;
    double sum = 0;
    for (int k = 0; k < 4000; ++k) {
      Rng rng = Rng::derive(13, static_cast<std::uint64_t>(k));
      sum += parents[static_cast<std::size_t>(breed(rng, cfg, parents, fitness, child).parent)].count;
    }
    return sum / 4000;
  };
  const double off = mean_parent_size(1.0), mild = mean_parent_size(1.4), full = mean_parent_size(2.0);
  EXPECT_NEAR(off, mean_size, 0.1 * mean_size);
  EXPECT_LT(mild, off);
  EXPECT_LT(full, mild);
}

TEST(Selection, DecimationKeepsTheBestWithStableTies) {
  const std::vector<double> f = {0.2, 0.9, 0.5, 0.9, 0.1, 0.7};
  EXPECT_EQ(decimate(f, 3), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(decimate(f, 10).size(), 6u);
}

TEST(Selection, LexicographicParsimonyBreaksTiesBySize) {
  const std::vector<double> f = {0.5, 0.9, 0.9, 0.1};
  const std::vector<int> sizes = {3, 40, 12, 5};
  EXPECT_EQ(decimate(f, 2, &sizes), (std::vector<int>{2, 1}));
  EXPECT_EQ(decimate(f, 2), (std::vector<int>{1, 2}));  // without sizes: the lower index
}

// Epsilon-lexicase picks the specialists of each run, never the individuals
// that are best on none; an individual without run scores (it could not be
// evaluated) counts as 0 on every run.
TEST(Selection, LexicaseSelectsTheSpecialistsOfEachRun) {
  std::vector<std::vector<double>> scores(10, std::vector<double>{0.0, 0.0});
  scores[3] = {1.0, 0.0};
  scores[7] = {0.0, 1.0};
  scores[9].clear();
  const LexicaseCases c = lexicase_cases(scores);
  ASSERT_EQ(c.epsilon.size(), 2u);
  EXPECT_EQ(c.epsilon[0], 0.0);  // most score 0: the median absolute deviation is 0
  EXPECT_EQ(c.scores[9], (std::vector<double>{0.0, 0.0}));
  std::vector<int> pool(10);
  for (int i = 0; i < 10; ++i) pool[i] = i;
  int picked[10] = {};
  for (int k = 0; k < 2000; ++k) {
    Rng rng = Rng::derive(5, static_cast<std::uint64_t>(k));
    ++picked[lexicase_select(rng, c, pool)];
  }
  EXPECT_EQ(picked[3] + picked[7], 2000);
  EXPECT_NEAR(picked[3], 1000, 120);
  // Within epsilon of the best: with a spread-out population, near-best
  // individuals survive a case too.
  std::vector<std::vector<double>> spread;
  for (int i = 0; i < 9; ++i) spread.push_back({0.1 * i});
  spread.push_back({0.79});
  const LexicaseCases d = lexicase_cases(spread);
  EXPECT_GT(d.epsilon[0], 0.0);
  bool near_best = false;
  for (int k = 0; k < 200; ++k) {
    Rng rng = Rng::derive(6, static_cast<std::uint64_t>(k));
    near_best = near_best || lexicase_select(rng, d, pool) == 9;
  }
  EXPECT_TRUE(near_best);
}

// Lexicographic parsimony in lexicase: of those left after the last run the
// smaller of two drawn, so sizes settle ties and never override a run.
TEST(Selection, LexicaseWithSizesPrefersTheSmallerOfThoseLeft) {
  const std::vector<int> pool{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<int> sizes(10);
  for (int i = 0; i < 10; ++i) sizes[i] = 10 * (i + 1);
  const LexicaseCases tied = lexicase_cases(std::vector<std::vector<double>>(10, std::vector<double>{1.0, 1.0}));
  int smallest = 0, largest = 0, uniform_smallest = 0;
  for (int k = 0; k < 4000; ++k) {
    Rng rng = Rng::derive(7, static_cast<std::uint64_t>(k));
    const int pick = lexicase_select(rng, tied, pool, &sizes);
    smallest += pick == 0;
    largest += pick == 9;
    Rng again = Rng::derive(7, static_cast<std::uint64_t>(k));
    uniform_smallest += lexicase_select(again, tied, pool) == 0;
  }
  // The smaller of two of ten: the smallest with odds 19/100, the largest 1/100.
  EXPECT_NEAR(smallest, 760, 110);
  EXPECT_NEAR(largest, 40, 30);
  EXPECT_NEAR(uniform_smallest, 400, 80);
  // A specialist wins its run whatever its size.
  std::vector<std::vector<double>> scores(10, std::vector<double>{0.0, 0.0});
  scores[9] = {1.0, 0.0};
  scores[8] = {0.0, 1.0};
  const LexicaseCases c = lexicase_cases(scores);
  for (int k = 0; k < 200; ++k) {
    Rng rng = Rng::derive(8, static_cast<std::uint64_t>(k));
    const int pick = lexicase_select(rng, c, pool, &sizes);
    EXPECT_TRUE(pick == 8 || pick == 9) << pick;
  }
}

}  // namespace
}  // namespace korevo::evolve
