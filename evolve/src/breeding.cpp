#include "korevo/evolve/breeding.hpp"

#include <algorithm>
#include <numeric>

namespace korevo::evolve {

const char* variation_name(Variation v) {
  switch (v) {
    case Variation::Crossover: return "crossover";
    case Variation::StandardMutation: return "standard mutation";
    case Variation::ShrinkMutation: return "shrink mutation";
    case Variation::SwapMutation: return "swap mutation";
    case Variation::EphemeralMutation: return "ephemeral mutation";
  }
  return "?";
}

namespace {

int tournament(Rng& rng, const std::vector<double>& fitness, int size) {
  const auto n = static_cast<std::uint32_t>(fitness.size());
  int best = static_cast<int>(rng.below(n));
  for (int k = 1; k < size; ++k) {
    const int c = static_cast<int>(rng.below(n));
    if (fitness[c] > fitness[best] || (fitness[c] == fitness[best] && c < best)) best = c;
  }
  return best;
}

Variation draw_variation(Rng& rng, const BreedingConfig& c) {
  const double w[kVariationCount] = {c.crossover, c.standard_mutation, c.shrink_mutation, c.swap_mutation,
                                     c.ephemeral_mutation};
  double total = 0;
  for (double x : w) total += x;
  double r = rng.unit() * total;
  for (int k = 0; k < kVariationCount; ++k) {
    if (r < w[k]) return static_cast<Variation>(k);
    r -= w[k];
  }
  return Variation::Crossover;  // rounding at the top end
}

}  // namespace

BreedResult breed(Rng& rng, const BreedingConfig& cfg, const std::vector<Program>& parents,
                  const std::vector<double>& fitness, Program& child) {
  static thread_local Program other;
  const Variation v = draw_variation(rng, cfg);
  const int first = tournament(rng, fitness, cfg.tournament_size);
  const Program& p = parents[first];
  const OperatorConfig& oc = cfg.operators;
  bool ok = false;
  switch (v) {
    case Variation::Crossover: {
      const Program& q = parents[tournament(rng, fitness, cfg.tournament_size)];
      ok = crossover(rng, oc, p, q, child, other);
      break;
    }
    case Variation::StandardMutation: ok = standard_mutation(rng, oc, p, child); break;
    case Variation::ShrinkMutation: ok = shrink_mutation(rng, oc, p, child); break;
    case Variation::SwapMutation: ok = swap_mutation(rng, oc, p, child); break;
    case Variation::EphemeralMutation: ok = ephemeral_mutation(rng, oc, p, child); break;
  }
  ok = ok && within_limits(child, oc);
  if (!ok) child = p;
  return BreedResult{v, ok, first};
}

std::vector<int> decimate(const std::vector<double>& fitness, int keep) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fitness[a] > fitness[b]; });
  order.resize(static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(keep), order.size())));
  return order;
}

}  // namespace korevo::evolve
