#pragma once
// Breeding and selection, as Open BEAGLE composes them for the seed paper:
// oversize (breed children from the parents, each by exactly one operator
// drawn by weight) and decimation (keep the best N of parents and children),
// an elitist (mu + lambda) truncation.
#include <cstdint>
#include <vector>

#include "korevo/evolve/operators.hpp"

namespace korevo::evolve {

// How parents are drawn for breeding.
//   tournament: the best of tournament_size drawn uniformly (the paper's);
//   lexicase:   epsilon-lexicase over the runs (La Cava et al., 2019): the
//               runs in random order, keeping at each the individuals within
//               epsilon (the run's median absolute deviation) of its best,
//               so that specialists of some lines breed too.
enum class ParentSelection : std::uint8_t { Tournament, Lexicase };

struct BreedingConfig {
  // Operator weights (normalised by their sum): Table 1 of the paper, and
  // ephemeral constant mutation, which the table does not list.
  double crossover = 0.90, standard_mutation = 0.05, shrink_mutation = 0.05, swap_mutation = 0.05,
         ephemeral_mutation = 0.05;
  int tournament_size = 2;  // parents are drawn by tournament (1: uniformly)
  ParentSelection parent_selection = ParentSelection::Tournament;
  // Lexicographic parsimony (Luke and Panait, 2002): of two individuals with
  // equal fitness, the smaller wins, in tournaments and in decimation.
  bool lexicographic_parsimony = false;
  // In lexicase (parents and survivors): of two drawn from those the last
  // run leaves, the smaller. Without it lexicase has no size pressure: once
  // a population scores alike on every run it drifts to the depth limit.
  bool lexicase_parsimony = false;
  // Double tournament (Luke and Panait, 2002), D in [1, 2]: each parent is
  // the smaller of two contestants, each drawn by the selection above, with
  // probability D / 2 (the larger otherwise; equal sizes: the first). A
  // size pressure that acts when fitnesses differ too; 1 is off (no draw).
  double size_tournament = 1.0;
  OperatorConfig operators;
};

// The runs' scores of a population for lexicase selection, with each run's
// epsilon.
struct LexicaseCases {
  std::vector<std::vector<double>> scores;  // [individual][run]
  std::vector<double> epsilon;              // [run]
};
LexicaseCases lexicase_cases(std::vector<std::vector<double>> scores);
// One individual of `pool` (indices into c.scores) by epsilon-lexicase.
// Several left after the last run: one of them at random, or, given their
// sizes (indexed like c.scores), the smaller of two drawn at random.
int lexicase_select(Rng& rng, const LexicaseCases& c, const std::vector<int>& pool,
                    const std::vector<int>* sizes = nullptr);

enum class Variation : std::uint8_t { Crossover, StandardMutation, ShrinkMutation, SwapMutation, EphemeralMutation };
inline constexpr int kVariationCount = 5;
const char* variation_name(Variation v);

struct BreedResult {
  Variation variation;
  bool applied;  // false: the operator failed (no fitting point, a limit) and the parent was copied
  int parent;    // index of the (first) parent
};

// One child from the parents, always within the limits. A crossover keeps
// the first of its two offspring, so every child slot depends on its own
// random stream only.
// `cases` is needed with lexicase parent selection.
BreedResult breed(Rng& rng, const BreedingConfig& cfg, const std::vector<Program>& parents,
                  const std::vector<double>& fitness, Program& child, const LexicaseCases* cases = nullptr);

// Indices of the `keep` best by fitness (higher is better); ties go to the
// smaller program when `sizes` is given (lexicographic parsimony), then to
// the lower index, so the order of evaluation never matters.
std::vector<int> decimate(const std::vector<double>& fitness, int keep, const std::vector<int>* sizes = nullptr);

}  // namespace korevo::evolve
