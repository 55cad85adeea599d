#include "korevo/evolve/evolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "korevo/core/program_text.hpp"

namespace korevo::evolve {
namespace {

constexpr std::uint64_t kInitStream = 0x1417, kBreedStream = 0xB4EED, kSurviveStream = 0x5A7E;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<int> best_of_population(const EvolutionConfig& c, const EvolutionState& s, int keep) {
  std::vector<int> sizes(s.population.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) sizes[i] = s.population[i].count;
  return decimate(s.fitness, keep, c.breeding.lexicographic_parsimony ? &sizes : nullptr);
}

Evolver::Evolver(const EvolutionConfig& config, Evaluator& evaluator) : config_(config), evaluator_(evaluator) {}

GenerationStats Evolver::summarise(const EvolutionState& s, int generation, long evaluations, int failures,
                                   double children_mean, double wall_s) const {
  GenerationStats g;
  g.generation = generation;
  g.stage = desktop::stage_name(stage_of(config_, generation));
  const double n = static_cast<double>(s.population.size());
  double sum = 0, sum2 = 0, depth = 0, size = 0;
  for (std::size_t i = 0; i < s.population.size(); ++i) {
    sum += s.fitness[i];
    sum2 += s.fitness[i] * s.fitness[i];
    ProgramShape shape;
    check_program(s.population[i], &shape);
    depth += shape.depth;
    size += s.population[i].count;
    g.max_depth = std::max(g.max_depth, shape.depth);
    g.max_size = std::max<int>(g.max_size, s.population[i].count);
  }
  const auto best = static_cast<std::size_t>(best_of_population(config_, s, 1).front());
  g.best = s.fitness[best];
  g.best_visited = s.visited[best];
  g.mean = sum / n;
  g.sd = std::sqrt(std::max(0.0, sum2 / n - g.mean * g.mean));
  g.mean_depth = depth / n;
  g.mean_size = size / n;
  g.evaluations = evaluations;
  g.failures = failures;
  g.wall_s = wall_s;
  g.children_mean = children_mean;
  return g;
}

namespace {

// The mean fitness of evals[first, end): the children before survival.
double mean_fitness(const std::vector<Evaluation>& evals, std::size_t first) {
  if (first >= evals.size()) return 0;
  double sum = 0;
  for (std::size_t i = first; i < evals.size(); ++i) sum += evals[i].fitness;
  return sum / static_cast<double>(evals.size() - first);
}

// Appends `keep` of the candidates to s, best first: the best by fitness
// (decimation), or the best and then lexicase's choice (rng used only then).
void keep_best(const EvolutionConfig& config, Rng& rng, std::vector<Program>& programs, std::vector<Evaluation>& evals,
               int keep, EvolutionState& s) {
  std::vector<double> f(evals.size());
  std::vector<int> sizes(evals.size());
  for (std::size_t i = 0; i < evals.size(); ++i) f[i] = evals[i].fitness, sizes[i] = programs[i].count;
  const std::vector<int>* parsimony = config.breeding.lexicographic_parsimony ? &sizes : nullptr;
  std::vector<int> order = decimate(f, keep, parsimony);
  if (config.survival == Survival::Lexicase && static_cast<int>(evals.size()) > keep && keep > 1) {
    std::vector<std::vector<double>> scores(evals.size());
    for (std::size_t i = 0; i < evals.size(); ++i) scores[i] = evals[i].cases;
    const LexicaseCases cases = lexicase_cases(std::move(scores));
    const std::vector<int> ranked = decimate(f, static_cast<int>(evals.size()), parsimony);
    std::vector<int> chosen{ranked.front()}, pool(ranked.begin() + 1, ranked.end());
    std::sort(pool.begin(), pool.end());
    while (static_cast<int>(chosen.size()) < keep && !pool.empty()) {
      const int pick = lexicase_select(rng, cases, pool, config.breeding.lexicase_parsimony ? &sizes : nullptr);
      chosen.push_back(pick);
      pool.erase(std::find(pool.begin(), pool.end(), pick));
    }
    // Best first, as decimation leaves them.
    std::vector<double> fc;
    std::vector<int> sc;
    for (int i : chosen) fc.push_back(f[static_cast<std::size_t>(i)]), sc.push_back(sizes[static_cast<std::size_t>(i)]);
    order.clear();
    for (int k : decimate(fc, keep, parsimony ? &sc : nullptr)) order.push_back(chosen[static_cast<std::size_t>(k)]);
  }
  for (int i : order) {
    s.population.push_back(programs[static_cast<std::size_t>(i)]);
    s.fitness.push_back(evals[static_cast<std::size_t>(i)].fitness);
    s.visited.push_back(evals[static_cast<std::size_t>(i)].visited);
    s.cases.push_back(evals[static_cast<std::size_t>(i)].cases);
  }
}

void clear_population(EvolutionState& s) {
  s.population.clear();
  s.fitness.clear();
  s.visited.clear();
  s.cases.clear();
}

// Survival deme by deme: deme d keeps its deme_size() of the candidates
// `of(d)` names, in slots [d * size, (d + 1) * size), each deme best first.
// Deme 0's stream is the one a single population uses.
template <class CandidatesOf>
void survive_by_deme(const EvolutionConfig& config, int generation, std::vector<Program>& programs,
                     std::vector<Evaluation>& evals, CandidatesOf of, EvolutionState& s) {
  clear_population(s);
  for (int d = 0; d < config.demes; ++d) {
    std::vector<Program> p;
    std::vector<Evaluation> e;
    for (std::size_t i : of(d)) p.push_back(programs[i]), e.push_back(evals[i]);
    Rng rng =
        Rng::derive(config.seed, kSurviveStream, static_cast<std::uint64_t>(generation), static_cast<std::uint64_t>(d));
    keep_best(config, rng, p, e, config.deme_size(), s);
  }
}

// Each deme's best `migrants` replace the worst of the next deme (a ring),
// all taken before any arrives; the deme is then sorted best first again.
void migrate(const EvolutionConfig& config, EvolutionState& s) {
  const int n = config.deme_size(), m = config.migrants;
  const EvolutionState before = s;
  std::vector<int> sizes(s.population.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) sizes[i] = s.population[i].count;
  for (int d = 0; d < config.demes; ++d) {
    const int to = (d + 1) % config.demes;
    for (int k = 0; k < m; ++k) {
      const auto from = static_cast<std::size_t>(d * n + k), slot = static_cast<std::size_t>(to * n + n - m + k);
      s.population[slot] = before.population[from];
      s.fitness[slot] = before.fitness[from];
      s.visited[slot] = before.visited[from];
      s.cases[slot] = before.cases[from];
      sizes[slot] = sizes[from];
    }
  }
  const EvolutionState arrived = s;
  for (int d = 0; d < config.demes; ++d) {
    const auto first = static_cast<std::size_t>(d * n);
    std::vector<double> f(s.fitness.begin() + static_cast<std::ptrdiff_t>(first),
                          s.fitness.begin() + static_cast<std::ptrdiff_t>(first + static_cast<std::size_t>(n)));
    std::vector<int> z(sizes.begin() + static_cast<std::ptrdiff_t>(first),
                       sizes.begin() + static_cast<std::ptrdiff_t>(first + static_cast<std::size_t>(n)));
    const std::vector<int> order = decimate(f, n, config.breeding.lexicographic_parsimony ? &z : nullptr);
    for (int k = 0; k < n; ++k) {
      const std::size_t to = first + static_cast<std::size_t>(k), from = first + static_cast<std::size_t>(order[k]);
      s.population[to] = arrived.population[from];
      s.fitness[to] = arrived.fitness[from];
      s.visited[to] = arrived.visited[from];
      s.cases[to] = arrived.cases[from];
    }
  }
}

int report_failures(const std::vector<Program>& programs, const std::vector<Evaluation>& evals, int generation,
                    const std::function<void(int, const std::string&, const std::string&)>& on_failure) {
  int n = 0;
  for (std::size_t i = 0; i < evals.size(); ++i)
    if (!evals[i].failure.empty()) {
      ++n;
      if (on_failure) on_failure(generation, format_expression(programs[i]), evals[i].failure);
    }
  return n;
}

// Two programs are the same tree with the same constants and masks.
bool same_program(const Program& a, const Program& b) {
  if (a.count != b.count || a.mask_count != b.mask_count) return false;
  for (int i = 0; i < a.count; ++i)
    if (a.nodes[i].sig != b.nodes[i].sig || a.nodes[i].size != b.nodes[i].size || a.nodes[i].value != b.nodes[i].value)
      return false;
  for (int m = 0; m < a.mask_count; ++m)
    if (a.masks[m].side != b.masks[m].side ||
        std::memcmp(a.masks[m].coef, b.masks[m].coef, static_cast<std::size_t>(a.masks[m].side) * a.masks[m].side) != 0)
      return false;
  return true;
}

}  // namespace

void Evolver::evaluate_distinct(const std::vector<const Program*>& batch, int generation,
                                std::vector<Evaluation>& out) {
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> seen;  // hash -> indices into `distinct`
  std::vector<const Program*> distinct;
  std::vector<std::size_t> which(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    std::vector<std::size_t>& same_hash = seen[program_hash(*batch[i])];
    auto it = std::find_if(same_hash.begin(), same_hash.end(),
                           [&](std::size_t d) { return same_program(*distinct[d], *batch[i]); });
    if (it != same_hash.end()) {
      which[i] = *it;
    } else {
      which[i] = distinct.size();
      same_hash.push_back(distinct.size());
      distinct.push_back(batch[i]);
    }
  }
  std::vector<Evaluation> evaluated;
  evaluator_.evaluate(distinct, generation, evaluated);
  out.resize(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) out[i] = evaluated[which[i]];
  last_distinct_ = static_cast<long>(distinct.size());
}

void Evolver::initialise(EvolutionState& s) {
  s.evaluations = 0;
  s.stats.clear();
  s.hall_of_fame.clear();
  start_population(s, 0);
}

void Evolver::start_population(EvolutionState& s, int g) {
  const auto t0 = std::chrono::steady_clock::now();
  // A restart: the settled population's validation candidates stay
  // candidates (in the hall of fame, as its last generation's).
  if (g > 0 && config_.validation_lines > 0) enter_hall_of_fame(s, config_.validation_candidates);
  // Program i comes from stream i whatever the ratio: the first population
  // are the programs a ratio of 1 draws. A restart's attempt k draws from
  // streams of its own (the first attempt's are k = 0's).
  const int drawn = config_.population * config_.initial_ratio;
  const auto attempt = static_cast<std::uint64_t>(attempt_of(config_, g));
  std::vector<Program> programs(static_cast<std::size_t>(drawn));
  for (int i = 0; i < drawn; ++i) {
    Rng rng = Rng::derive(config_.seed, kInitStream, static_cast<std::uint64_t>(i), attempt);
    if (!ramped_program(rng, config_.generator, programs[static_cast<std::size_t>(i)]))
      programs[static_cast<std::size_t>(i)] = Program{};  // cannot happen with sane depths; evaluated as a failure
  }
  std::vector<const Program*> batch;
  for (const Program& p : programs) batch.push_back(&p);
  std::vector<Evaluation> evals;
  evaluate_distinct(batch, g, evals);
  const int failures = report_failures(programs, evals, g, on_failure);
  const double children_mean = mean_fitness(evals, 0);
  // Deme d draws every demes-th program (one population: all of them).
  survive_by_deme(
      config_, g, programs, evals,
      [&](int d) {
        std::vector<std::size_t> of;
        for (std::size_t i = static_cast<std::size_t>(d); i < programs.size();
             i += static_cast<std::size_t>(config_.demes))
          of.push_back(i);
        return of;
      },
      s);
  s.generation = g;
  s.evaluations += static_cast<long>(batch.size());
  s.stats.push_back(summarise(s, g, static_cast<long>(batch.size()), failures, children_mean, seconds_since(t0)));
  enter_hall_of_fame(s, config_.hall_of_fame);
}

void Evolver::enter_hall_of_fame(EvolutionState& s, int best) const {
  if (best <= 0) return;
  for (const int i : best_of_population(config_, s, std::min<int>(best, static_cast<int>(s.population.size())))) {
    const Program& p = s.population[static_cast<std::size_t>(i)];
    const bool known = std::any_of(s.hall_of_fame.begin(), s.hall_of_fame.end(),
                                   [&](const HallOfFameEntry& e) { return same_program(e.program, p); });
    if (!known)
      s.hall_of_fame.push_back(HallOfFameEntry{p, s.generation, s.fitness[static_cast<std::size_t>(i)],
                                               s.visited[static_cast<std::size_t>(i)]});
  }
}

void Evolver::next_generation(EvolutionState& s) {
  const int g = s.generation + 1;
  if (attempt_generation(config_, g) == 0) return start_population(s, g);  // a restart
  const auto t0 = std::chrono::steady_clock::now();
  // Oversize: the children, each from its own stream, deme d's from its
  // own parents, in the children's d-th block.
  const int n_children = config_.children(), per_deme = n_children / config_.demes, n = config_.deme_size();
  std::vector<Program> programs(s.population);
  programs.resize(s.population.size() + static_cast<std::size_t>(n_children));
  for (int d = 0; d < config_.demes; ++d) {
    const auto first = s.population.begin() + static_cast<std::ptrdiff_t>(d * n);
    const std::vector<Program> parents(first, first + n);
    const std::vector<double> fitness(s.fitness.begin() + d * n, s.fitness.begin() + (d + 1) * n);
    LexicaseCases cases;
    if (config_.breeding.parent_selection == ParentSelection::Lexicase)
      cases = lexicase_cases(std::vector<std::vector<double>>(s.cases.begin() + d * n, s.cases.begin() + (d + 1) * n));
    for (int k = d * per_deme; k < (d + 1) * per_deme; ++k) {
      Rng rng = Rng::derive(config_.seed, kBreedStream, static_cast<std::uint64_t>(g), static_cast<std::uint64_t>(k));
      breed(rng, config_.breeding, parents, fitness, programs[s.population.size() + static_cast<std::size_t>(k)],
            &cases);
    }
  }
  // Evaluate on this generation's lines: the children, and the parents again
  // unless their old scores are kept. Parents that meet the same lines in the
  // same stage and scenarios as last generation would score the same (an
  // evaluation is a function of the program and the lines): they are not
  // evaluated again.
  const int last_run = config_.runs - 1;
  const bool same_lines = line_epoch(config_, g) == line_epoch(config_, g - 1) &&
                          stage_of(config_, g) == stage_of(config_, g - 1) &&
                          run_scenario(config_, g, last_run) == run_scenario(config_, g - 1, last_run);
  const std::size_t first = config_.reevaluate_parents && !same_lines ? 0 : s.population.size();
  std::vector<const Program*> batch;
  for (std::size_t i = first; i < programs.size(); ++i) batch.push_back(&programs[i]);
  std::vector<Evaluation> fresh;
  evaluate_distinct(batch, g, fresh);
  std::vector<Evaluation> evals(programs.size());
  for (std::size_t i = 0; i < first; ++i)
    evals[i] = Evaluation{s.fitness[i], s.visited[i], i < s.cases.size() ? s.cases[i] : std::vector<double>{}, {}};
  for (std::size_t i = first; i < programs.size(); ++i) evals[i] = fresh[i - first];
  std::vector<Program> evaluated(programs.begin() + static_cast<std::ptrdiff_t>(first), programs.end());
  const int failures = report_failures(evaluated, fresh, g, on_failure);
  const double children_mean = mean_fitness(evals, s.population.size());
  // Survival: each deme among its parents and its children.
  const std::size_t parents = s.population.size();
  survive_by_deme(
      config_, g, programs, evals,
      [&](int d) {
        std::vector<std::size_t> of;
        for (int k = d * n; k < (d + 1) * n; ++k) of.push_back(static_cast<std::size_t>(k));
        for (int k = d * per_deme; k < (d + 1) * per_deme; ++k) of.push_back(parents + static_cast<std::size_t>(k));
        return of;
      },
      s);
  if (config_.demes > 1 && config_.migrants > 0 && g % config_.migration_interval == 0) migrate(config_, s);
  s.generation = g;
  s.evaluations += static_cast<long>(batch.size());
  s.stats.push_back(summarise(s, g, static_cast<long>(batch.size()), failures, children_mean, seconds_since(t0)));
  enter_hall_of_fame(s, config_.hall_of_fame);
}

namespace {
const Program& program_of(const EvolutionState& s, const Evolver::ValidationCandidate& c) {
  return c.hall >= 0 ? s.hall_of_fame[static_cast<std::size_t>(c.hall)].program
                     : s.population[static_cast<std::size_t>(c.individual)];
}
}  // namespace

HallOfFameEntry Evolver::candidate(const EvolutionState& s, const ValidationCandidate& c) {
  if (c.hall >= 0) return s.hall_of_fame[static_cast<std::size_t>(c.hall)];
  const auto i = static_cast<std::size_t>(c.individual);
  return HallOfFameEntry{s.population[i], s.generation, s.fitness[i], s.visited[i]};
}

int Evolver::pick_best(const EvolutionState& s, double* score, const std::function<bool(const Program&)>& acceptable,
                       bool* accepted) {
  if (score) *score = -1;
  if (accepted) *accepted = true;
  last_validation_.clear();
  const int n = config_.validation_lines > 0
                    ? std::min<int>(config_.validation_candidates, static_cast<int>(s.population.size()))
                    : std::min<int>(1, static_cast<int>(s.population.size()));
  if (n <= 0) return 0;
  std::vector<ValidationCandidate> rows;
  for (const int i : best_of_population(config_, s, n)) rows.push_back(ValidationCandidate{i, -1, 0, {}, 0});
  // The hall of fame's programs that are not candidates already.
  if (config_.validation_lines > 0)
    for (std::size_t h = 0; h < s.hall_of_fame.size(); ++h) {
      const Program& p = s.hall_of_fame[h].program;
      const bool known = std::any_of(rows.begin(), rows.end(),
                                     [&](const ValidationCandidate& r) { return same_program(program_of(s, r), p); });
      if (!known) rows.push_back(ValidationCandidate{-1, static_cast<int>(h), 0, {}, 0});
    }
  if (config_.validation_lines > 0) {
    // The validation lines are the same every generation, and so are their
    // stages with validation_stages "every": a program validated at an
    // earlier pick keeps its score (the evaluation is a function of the
    // program and the lines), so only new programs are run.
    const int key = config_.validate_every_stage ? -1 : s.generation;
    const auto known = [&](const Program& p) {
      return std::find_if(validated_.begin(), validated_.end(),
                          [&](const Validated& v) { return v.key == key && same_program(v.program, p); });
    };
    std::vector<const Program*> batch;
    for (const ValidationCandidate& r : rows)
      if (known(program_of(s, r)) == validated_.end()) batch.push_back(&program_of(s, r));
    std::vector<Evaluation> evals;
    if (!batch.empty()) evaluator_.evaluate(batch, validation_generation(s.generation), evals);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const Evaluation& e = evals[i];
      Validated v{*batch[i], key, e.fitness, {}};
      double sum[3] = {}, count[3] = {};
      for (std::size_t k = 0; k < e.cases.size(); ++k) {
        const int stage = static_cast<int>(validation_stage(config_, s.generation, static_cast<int>(k)));
        sum[stage] += e.cases[k], count[stage] += 1;
      }
      for (int t = 0; t < 3; ++t) v.stage[t] = count[t] > 0 ? sum[t] / count[t] : -1;
      validated_.push_back(v);
    }
    last_validated_ = static_cast<long>(batch.size());
    for (ValidationCandidate& r : rows) {
      const Validated& v = *known(program_of(s, r));
      r.mean = v.mean;
      std::copy(std::begin(v.stage), std::end(v.stage), std::begin(r.stage));
    }
  }
  // Best first; a tie keeps the population's order, then the hall's.
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ValidationCandidate& a, const ValidationCandidate& b) { return a.mean > b.mean; });
  std::size_t best = 0;
  if (acceptable) {
    std::size_t k = 0;
    for (; k < rows.size(); ++k) {
      const bool ok = acceptable(program_of(s, rows[k]));
      rows[k].probe = ok ? 1 : -1;
      if (ok) break;
    }
    if (k < rows.size())
      best = k;
    else if (accepted)
      *accepted = false;
  }
  if (score && config_.validation_lines > 0) *score = rows[best].mean;
  last_validation_ = rows;
  return static_cast<int>(best);
}

double seconds_left(const std::vector<GenerationStats>& stats, int generations) {
  if (stats.empty()) return 0;
  constexpr double kGrowthOffset = 20;  // a generation g costs about c * (g + 20)
  double sum = 0, centre = 0;
  int n = 0;
  for (auto it = stats.rbegin(); it != stats.rend() && n < 3 && it->generation > 0; ++it, ++n)
    sum += it->wall_s, centre += it->generation;
  if (n == 0)  // only generation 0: the best guess there is
    return stats.back().wall_s * std::max(0, generations - stats.back().generation);
  const double per = sum / n / (centre / n + kGrowthOffset);
  double left = 0;
  for (int g = stats.back().generation + 1; g <= generations; ++g) left += per * (g + kGrowthOffset);
  return left;
}

double final_seconds(const GenerationStats& last, const EvolutionConfig& c, int assess_lines) {
  if (last.evaluations <= 0) return 0;
  const double per_run = last.wall_s / (static_cast<double>(last.evaluations) * c.runs);
  // Validation: each candidate (the hall of fame's at most one a generation
  // each) on every validation line, and the oracle there.
  const int candidates = c.validation_candidates + c.hall_of_fame * (last.generation + 1);
  const int validation = c.validation_lines > 0 ? (candidates + 1) * c.validation_lines : 0;
  // Each assessment line: the oracle, then the best clean and noisy in each
  // of the three stages, in both scenarios; and three paths drawn.
  const int assessment = assess_lines * 2 * (1 + 2 * 3);
  return per_run * (validation + assessment + 3);
}

}  // namespace korevo::evolve
