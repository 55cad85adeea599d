#pragma once
// Breeding and selection, as Open BEAGLE composes them for the seed paper:
// oversize (breed children from the parents, each by exactly one operator
// drawn by weight) and decimation (keep the best N of parents and children),
// an elitist (mu + lambda) truncation.
#include <cstdint>
#include <vector>

#include "korevo/evolve/operators.hpp"

namespace korevo::evolve {

struct BreedingConfig {
  // Operator weights (normalised by their sum): Table 1 of the paper, and
  // ephemeral constant mutation, which the table does not list.
  double crossover = 0.90, standard_mutation = 0.05, shrink_mutation = 0.05, swap_mutation = 0.05,
         ephemeral_mutation = 0.05;
  int tournament_size = 2;  // parents are drawn by tournament (1: uniformly)
  OperatorConfig operators;
};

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
BreedResult breed(Rng& rng, const BreedingConfig& cfg, const std::vector<Program>& parents,
                  const std::vector<double>& fitness, Program& child);

// Indices of the `keep` best by fitness (higher is better); ties go to the
// lower index, so the order of evaluation never matters.
std::vector<int> decimate(const std::vector<double>& fitness, int keep);

}  // namespace korevo::evolve
