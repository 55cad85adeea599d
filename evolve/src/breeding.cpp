#include "korevo/evolve/breeding.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace korevo::evolve {

const char* variation_name(Variation v) {
  switch (v) {
    case Variation::Crossover:
      return "crossover";
    case Variation::StandardMutation:
      return "standard mutation";
    case Variation::ShrinkMutation:
      return "shrink mutation";
    case Variation::SwapMutation:
      return "swap mutation";
    case Variation::EphemeralMutation:
      return "ephemeral mutation";
  }
  return "?";
}

namespace {

int tournament(Rng& rng, const std::vector<double>& fitness, int size, const std::vector<Program>* parsimony) {
  const auto n = static_cast<std::uint32_t>(fitness.size());
  int best = static_cast<int>(rng.below(n));
  for (int k = 1; k < size; ++k) {
    const int c = static_cast<int>(rng.below(n));
    if (fitness[c] > fitness[best]) {
      best = c;
    } else if (fitness[c] == fitness[best]) {
      const int sc = parsimony ? (*parsimony)[c].count : 0, sb = parsimony ? (*parsimony)[best].count : 0;
      if (sc < sb || (sc == sb && c < best)) best = c;
    }
  }
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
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

LexicaseCases lexicase_cases(std::vector<std::vector<double>> scores) {
  LexicaseCases c;
  c.scores = std::move(scores);
  // An individual that could not be evaluated has no run scores: it scored 0
  // on every run.
  std::size_t runs = 0;
  for (const auto& s : c.scores) runs = std::max(runs, s.size());
  for (auto& s : c.scores) s.resize(runs, 0.0);
  for (std::size_t k = 0; k < runs; ++k) {
    std::vector<double> column;
    for (const auto& s : c.scores) column.push_back(s[k]);
    const double mid = median(column);
    for (double& x : column) x = std::abs(x - mid);
    c.epsilon.push_back(median(column));
  }
  return c;
}

int lexicase_select(Rng& rng, const LexicaseCases& c, const std::vector<int>& pool, const std::vector<int>* sizes) {
  std::vector<int> alive = pool, kept;
  const std::size_t runs = c.epsilon.size();
  std::vector<std::size_t> order(runs);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = runs; k > 1; --k)  // Fisher-Yates
    std::swap(order[k - 1], order[rng.below(static_cast<std::uint32_t>(k))]);
  for (const std::size_t run : order) {
    if (alive.size() <= 1) break;
    double best = -1e300;
    for (int i : alive) best = std::max(best, c.scores[static_cast<std::size_t>(i)][run]);
    kept.clear();
    for (int i : alive)
      if (c.scores[static_cast<std::size_t>(i)][run] >= best - c.epsilon[run]) kept.push_back(i);
    alive.swap(kept);
  }
  const auto n = static_cast<std::uint32_t>(alive.size());
  const int first = alive[rng.below(n)];
  if (!sizes || n == 1) return first;
  const int second = alive[rng.below(n)];
  const auto size = [&](int i) { return (*sizes)[static_cast<std::size_t>(i)]; };
  return size(second) < size(first) ? second : first;
}

BreedResult breed(Rng& rng, const BreedingConfig& cfg, const std::vector<Program>& parents,
                  const std::vector<double>& fitness, Program& child, const LexicaseCases* cases) {
  static thread_local Program other;
  static thread_local std::vector<int> everyone, sizes;
  const Variation v = draw_variation(rng, cfg);
  const std::vector<Program>* parsimony = cfg.lexicographic_parsimony ? &parents : nullptr;
  const bool lexicase = cfg.parent_selection == ParentSelection::Lexicase && cases && !cases->epsilon.empty();
  if (lexicase && everyone.size() != parents.size()) {
    everyone.resize(parents.size());
    std::iota(everyone.begin(), everyone.end(), 0);
  }
  if (lexicase && cfg.lexicase_parsimony) {
    sizes.resize(parents.size());
    for (std::size_t i = 0; i < parents.size(); ++i) sizes[i] = parents[i].count;
  }
  auto by_fitness = [&] {
    return lexicase ? lexicase_select(rng, *cases, everyone, cfg.lexicase_parsimony ? &sizes : nullptr)
                    : tournament(rng, fitness, cfg.tournament_size, parsimony);
  };
  auto select = [&] {
    const int a = by_fitness();
    if (cfg.size_tournament <= 1.0) return a;
    const int b = by_fitness();
    const int sa = parents[a].count, sb = parents[b].count;
    if (sa == sb) return a;
    const bool smaller_wins = rng.unit() < cfg.size_tournament / 2;
    return (sa < sb) == smaller_wins ? a : b;
  };
  const int first = select();
  const Program& p = parents[first];
  const OperatorConfig& oc = cfg.operators;
  bool ok = false;
  switch (v) {
    case Variation::Crossover: {
      const Program& q = parents[select()];
      ok = crossover(rng, oc, p, q, child, other);
      break;
    }
    case Variation::StandardMutation:
      ok = standard_mutation(rng, oc, p, child);
      break;
    case Variation::ShrinkMutation:
      ok = shrink_mutation(rng, oc, p, child);
      break;
    case Variation::SwapMutation:
      ok = swap_mutation(rng, oc, p, child);
      break;
    case Variation::EphemeralMutation:
      ok = ephemeral_mutation(rng, oc, p, child);
      break;
  }
  ok = ok && within_limits(child, oc);
  if (!ok) child = p;
  return BreedResult{v, ok, first};
}

std::vector<int> decimate(const std::vector<double>& fitness, int keep, const std::vector<int>* sizes) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (fitness[a] != fitness[b]) return fitness[a] > fitness[b];
    return sizes && (*sizes)[static_cast<std::size_t>(a)] < (*sizes)[static_cast<std::size_t>(b)];
  });
  order.resize(static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(keep), order.size())));
  return order;
}

}  // namespace korevo::evolve
