#include "korevo/evolve/evolution_config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "korevo/config/toml_table.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program.hpp"
#include "korevo/core/shared_subtrees.hpp"

namespace korevo::evolve {

using config::Table;

int EvolutionConfig::children() const {
  const double c = (ratio_counts_parents ? oversize_ratio - 1 : oversize_ratio) * population;
  return std::max(1, static_cast<int>(std::lround(c)));
}

std::uint64_t estimated_memory_bytes(const EvolutionConfig& c, int workers) {
  const std::uint64_t programs = std::max(std::uint64_t(c.population) + std::uint64_t(c.children()),
                                          std::uint64_t(c.population) * std::uint64_t(c.initial_ratio));
  const std::uint64_t per_program = 3 * sizeof(Program)                 // kept, bred, copies
                                    + 256 + 16 * std::uint64_t(c.runs)  // the evaluation and its cases
                                    + 12 * std::uint64_t(kMaxNodes);    // its checkpoint text, at most
  const std::uint64_t per_worker = Interpreter::storage_bytes() + sizeof(SharedSubtrees)  // the lever's, from above
                                   + (std::uint64_t{16} << 20);                           // cameras, world
  return (std::uint64_t{128} << 20) + programs * per_program + std::uint64_t(std::max(workers, 1)) * per_worker;
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? std::uint64_t(pages) * std::uint64_t(size) : 0;
}

int attempt_of(const EvolutionConfig& c, int g) { return c.restart_after > 0 ? g / (c.restart_after + 1) : 0; }

int attempt_generation(const EvolutionConfig& c, int g) { return c.restart_after > 0 ? g % (c.restart_after + 1) : g; }

desktop::Stage stage_of(const EvolutionConfig& c, int generation) {
  const int g = attempt_generation(c, generation);
  if (g < c.black_background_from) return desktop::Stage::Gray;
  return g >= c.fog_from ? desktop::Stage::BlackFog : desktop::Stage::Black;
}

desktop::Stage run_stage(const EvolutionConfig& c, int g, int run) {
  const desktop::Stage now = stage_of(c, g);
  if (!c.keep_earlier) return now;
  // The stages some generation up to g was in, newest first, the newest
  // newest_weight times.
  const int earlier = (now == desktop::Stage::BlackFog && c.fog_from > c.black_background_from) +
                      (now != desktop::Stage::Gray && c.black_background_from > 0);
  if (earlier == 0) return now;
  const int k = run % (c.newest_weight + earlier);
  if (k < c.newest_weight) return now;
  if (k == c.newest_weight && now == desktop::Stage::BlackFog && c.fog_from > c.black_background_from)
    return desktop::Stage::Black;
  return desktop::Stage::Gray;
}

desktop::Stage validation_stage(const EvolutionConfig& c, int g, int line) {
  if (!c.validate_every_stage) return run_stage(c, g, line);
  return desktop::kStages[line % 3];
}

desktop::Twin stage_twin(const EvolutionConfig& c, const config::RobotDescription& robot, desktop::Stage stage) {
  return desktop::Twin(robot, c.world, stage, c.simulation, c.camera);
}

desktop::Twin held_out_twin(const EvolutionConfig& c, const config::RobotDescription& robot, desktop::Stage stage) {
  return desktop::Twin(robot, c.held_out_world, stage, c.simulation, c.camera);
}

desktop::ScenarioKind run_scenario(const EvolutionConfig& c, int g, int run) {
  if (c.search_from < 0 || attempt_generation(c, g) < c.search_from) return c.world.scenario;
  const int searching = std::max(1, static_cast<int>(std::lround(c.search_share * c.runs)));
  return run >= c.runs - searching ? desktop::ScenarioKind::Search : c.world.scenario;
}

desktop::Twin run_twin(const EvolutionConfig& c, const config::RobotDescription& robot, int g, int run) {
  return stage_twin(c, robot, run_stage(c, g, run)).in_scenario(run_scenario(c, g, run));
}

namespace {

// A value as a message quotes it (1e-300, 0.5, 200).
std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

bool range(Table& t, bool ok, const std::string& what) {
  if (!ok && t.ok()) t.fail(t.source(), what);
  return ok;
}

}  // namespace

bool parse_evolution_config(const std::string& text, const std::string& name, EvolutionConfig& c, Error& err) {
  toml::table root;
  if (!config::parse_text(text, name, root, err)) return false;
  Table t(name, root, "", err);
  if (!config::check_format(t, "korevo-evolution 1")) return false;
  auto section = [&](const char* key, auto&& read) {
    if (!t.ok()) return;
    if (const toml::table* s = t.sub(key, false)) {
      Table st(name, *s, key, err);
      read(st);
      st.finish();
      t.absorb(st);
    }
  };
  section("evolution", [&](Table& s) {
    s.get("seed", c.seed);
    s.get("population", c.population);
    s.get("generations", c.generations);
    s.get("extend_below_validation", c.extend_below_validation);
    s.get("extend_to_generations", c.extend_to_generations);
    s.get("restart_after", c.restart_after);
    s.get("oversize_ratio", c.oversize_ratio);
    s.get("ratio_counts_parents", c.ratio_counts_parents);
    std::string survival = c.survival == Survival::Lexicase ? "lexicase" : "decimate";
    s.get("survival", survival);
    range(s, survival == "decimate" || survival == "lexicase",
          "evolution.survival: must be \"decimate\" or \"lexicase\"");
    c.survival = survival == "lexicase" ? Survival::Lexicase : Survival::Decimate;
    s.get("demes", c.demes);
    s.get("migration_interval", c.migration_interval);
    s.get("migrants", c.migrants);
    range(s, c.population >= 2 && c.population <= 100000,
          "evolution.population: must be in [2, 100000] (it is " + number(c.population) + ")");
    range(s, c.generations >= 0 && c.generations <= 100000,
          "evolution.generations: must be in [0, 100000] (it is " + number(c.generations) + ")");
    range(s, c.extend_below_validation >= 0 && c.extend_below_validation <= 1,
          "evolution.extend_below_validation: must be in [0, 1] (it is " + number(c.extend_below_validation) + ")");
    range(s, c.extend_to_generations >= 0 && c.extend_to_generations <= 100000,
          "evolution.extend_to_generations: must be in [0, 100000] (it is " + std::to_string(c.extend_to_generations) +
              ")");
    range(s, c.restart_after >= 0 && c.restart_after <= 100000,
          "evolution.restart_after: must be in [0, 100000] (it is " + number(c.restart_after) + ")");
    range(s, c.oversize_ratio >= 1.01 && c.oversize_ratio <= 100,
          "evolution.oversize_ratio: must be in [1.01, 100] (it is " + number(c.oversize_ratio) + ")");
    // Equal demes, each with children of its own and room for its migrants.
    const int deme = c.demes >= 1 ? c.population / c.demes : 0;
    range(s, c.demes >= 1 && c.demes <= 64 && c.population % c.demes == 0 && deme >= 2,
          "evolution.demes: must be in [1, 64] and divide the population into demes of 2 or more (it is " +
              number(c.demes) + ", the population " + number(c.population) + ")");
    range(s, c.demes <= 1 || c.children() % c.demes == 0,
          "evolution.demes: must divide the " + number(c.children()) + " children of a generation (it is " +
              number(c.demes) + ")");
    range(s, c.migration_interval >= 1 && c.migration_interval <= 100000,
          "evolution.migration_interval: must be in [1, 100000] (it is " + number(c.migration_interval) + ")");
    range(s, c.migrants >= 0 && c.migrants < deme,
          "evolution.migrants: must be in [0, deme size - 1 = " + number(deme - 1) + "] (it is " + number(c.migrants) +
              ")");
  });
  section("initialisation", [&](Table& s) {
    s.get("min_depth", c.generator.min_depth);
    s.get("max_depth", c.generator.max_depth);
    s.get("unit_constant_share", c.generator.unit_constant_share);
    s.get("gain_share", c.generator.gain_share);
    s.get("gain_min", c.generator.gain_min);
    s.get("gain_max", c.generator.gain_max);
    s.get("state_registers", c.generator.state_registers);
    s.get("last_outputs", c.generator.last_outputs);
    s.get("initial_ratio", c.initial_ratio);
    range(s, c.initial_ratio >= 1 && c.initial_ratio <= 100,
          "initialisation.initial_ratio: must be in [1, 100] (it is " + std::to_string(c.initial_ratio) + ")");
    range(s, c.generator.state_registers >= 0 && c.generator.state_registers <= kStateRegisters,
          "initialisation.state_registers: must be in [0, 4] (it is " + number(c.generator.state_registers) + ")");
    range(s, c.generator.gain_share >= 0 && c.generator.gain_share <= 1,
          "initialisation.gain_share: must be in [0, 1] (it is " + number(c.generator.gain_share) + ")");
    // A gain under Q16.16's step (1/65536) would be the constant 0.
    range(s,
          c.generator.gain_min >= 1.0 / 65536 && c.generator.gain_min <= c.generator.gain_max &&
              c.generator.gain_max <= 1000,
          "initialisation: 1/65536 <= gain_min <= gain_max <= 1000 is required (gain_min " +
              number(c.generator.gain_min) + ", gain_max " + number(c.generator.gain_max) +
              "; a gain under Q16.16's step rounds to 0)");
    range(s,
          c.generator.min_depth >= 2 && c.generator.min_depth <= c.generator.max_depth &&
              c.generator.max_depth <= kMaxDepth,
          "initialisation: 2 <= min_depth <= max_depth <= 17 is required");
    range(s, c.generator.unit_constant_share >= 0 && c.generator.unit_constant_share <= 1,
          "initialisation.unit_constant_share: must be in [0, 1] (it is " + number(c.generator.unit_constant_share) +
              ")");
  });
  section("operators", [&](Table& s) {
    BreedingConfig& b = c.breeding;
    s.get("crossover", b.crossover);
    s.get("standard_mutation", b.standard_mutation);
    s.get("shrink_mutation", b.shrink_mutation);
    s.get("swap_mutation", b.swap_mutation);
    s.get("ephemeral_mutation", b.ephemeral_mutation);
    s.get("tournament_size", b.tournament_size);
    s.get("internal_point_share", b.operators.internal_point_share);
    s.get("mutation_max_depth", b.operators.mutation_max_depth);
    s.get("max_depth", b.operators.max_depth);
    s.get("branch_first", b.operators.branch_first);
    s.get("lexicographic_parsimony", b.lexicographic_parsimony);
    s.get("lexicase_parsimony", b.lexicase_parsimony);
    s.get("size_tournament", b.size_tournament);
    range(s, b.size_tournament >= 1.0 && b.size_tournament <= 2.0,
          "operators.size_tournament: must be in [1, 2] (it is " + number(b.size_tournament) + ")");
    std::string parents = b.parent_selection == ParentSelection::Lexicase ? "lexicase" : "tournament";
    s.get("parent_selection", parents);
    range(s, parents == "tournament" || parents == "lexicase",
          "operators.parent_selection: must be \"tournament\" or \"lexicase\"");
    b.parent_selection = parents == "lexicase" ? ParentSelection::Lexicase : ParentSelection::Tournament;
    const double w[] = {b.crossover, b.standard_mutation, b.shrink_mutation, b.swap_mutation, b.ephemeral_mutation};
    double sum = 0;
    bool nonneg = true;
    for (double x : w) sum += x, nonneg = nonneg && x >= 0;
    range(s, nonneg && sum > 0, "operators: weights must not be negative and must not all be 0");
    range(s, b.tournament_size >= 1 && b.tournament_size <= 1000,
          "operators.tournament_size: must be in [1, 1000] (it is " + number(b.tournament_size) + ")");
    range(s, b.operators.internal_point_share >= 0 && b.operators.internal_point_share <= 1,
          "operators.internal_point_share: must be in [0, 1] (it is " + number(b.operators.internal_point_share) + ")");
    range(s, b.operators.mutation_max_depth >= 1 && b.operators.mutation_max_depth <= kMaxDepth,
          "operators.mutation_max_depth: must be in [1, 17] (it is " + number(b.operators.mutation_max_depth) + ")");
    range(s, b.operators.max_depth >= 3 && b.operators.max_depth <= kMaxDepth,
          "operators.max_depth: must be in [3, 17] (the interpreter's limit) (it is " + number(b.operators.max_depth) +
              ")");
  });
  section("evaluation", [&](Table& s) {
    desktop::SimulationConfig& sim = c.simulation;
    s.get("runs", c.runs);
    s.get("seconds", sim.seconds);
    s.get("physics_step_s", sim.physics_step_s);
    s.get("visit_distance_m", sim.visit_distance_m);
    s.get("food_seconds_per_segment", sim.food_seconds_per_segment);
    s.get("max_seconds", sim.max_seconds);
    s.get("reevaluate_parents", c.reevaluate_parents);
    s.get("lines_every", c.lines_every);
    s.get("line_pool", c.line_pool);
    s.get("validation_lines", c.validation_lines);
    s.get("validation_candidates", c.validation_candidates);
    s.get("hall_of_fame", c.hall_of_fame);
    std::string validation_stages = c.validate_every_stage ? "every" : "newest";
    s.get("validation_stages", validation_stages);
    range(s, validation_stages == "newest" || validation_stages == "every",
          "evaluation.validation_stages: must be \"newest\" or \"every\"");
    c.validate_every_stage = validation_stages == "every";
    std::string validation_noise = c.validate_without_noise ? "both" : "envelope";
    s.get("validation_noise", validation_noise);
    range(s, validation_noise == "envelope" || validation_noise == "both",
          "evaluation.validation_noise: must be \"envelope\" or \"both\"");
    c.validate_without_noise = validation_noise == "both";
    range(s, c.lines_every >= 1 && c.lines_every <= 100000,
          "evaluation.lines_every: must be in [1, 100000] (it is " + number(c.lines_every) + ")");
    range(s, c.validation_lines >= 0 && c.validation_lines <= 1000,
          "evaluation.validation_lines: must be in [0, 1000] (it is " + number(c.validation_lines) + ")");
    range(s, c.validation_candidates >= 1 && c.validation_candidates <= 100000,
          "evaluation.validation_candidates: must be in [1, 100000] (it is " + number(c.validation_candidates) + ")");
    range(s, c.hall_of_fame >= 0 && c.hall_of_fame <= 1000,
          "evaluation.hall_of_fame: must be in [0, 1000] (it is " + number(c.hall_of_fame) + ")");
    s.get("camera", c.camera);
    range(s, c.runs >= 1 && c.runs <= 1000, "evaluation.runs: must be in [1, 1000] (it is " + number(c.runs) + ")");
    range(s, c.line_pool == 0 || (c.line_pool >= c.runs && c.line_pool <= 1000),
          "evaluation.line_pool: must be 0 or in [runs, 1000] (it is " + number(c.line_pool) + ", runs " +
              number(c.runs) + ")");
    range(s,
          c.line_pool == 0 ||
              (c.survival != Survival::Lexicase && c.breeding.parent_selection != ParentSelection::Lexicase),
          "evaluation.line_pool: lexicase's cases are the runs, which a line pool gives each individual its own of");
    range(s, sim.seconds >= 0.1 && sim.seconds <= 3600,
          "evaluation.seconds: must be in [0.1, 3600] (it is " + number(sim.seconds) + "; a run is frames long)");
    range(s, sim.physics_step_s >= 1e-4 && sim.physics_step_s <= 0.005,
          "evaluation.physics_step_s: must be in [0.0001, 0.005] (it is " + number(sim.physics_step_s) + ")");
    range(s, sim.visit_distance_m > 0 && sim.visit_distance_m <= 1,
          "evaluation.visit_distance_m: must be in (0, 1] (it is " + number(sim.visit_distance_m) + ")");
    range(s, sim.food_seconds_per_segment >= 0 && sim.max_seconds >= sim.seconds && sim.max_seconds <= 3600,
          "evaluation: food_seconds_per_segment >= 0 and seconds <= max_seconds <= 3600 are required "
          "(food_seconds_per_segment " +
              number(sim.food_seconds_per_segment) + ", seconds " + number(sim.seconds) + ", max_seconds " +
              number(sim.max_seconds) + ")");
    range(s, c.camera == "planar" || c.camera == "osmesa", "evaluation.camera: must be \"planar\" or \"osmesa\"");
  });
  section("fitness", [&](Table& s) {
    s.get("visited", c.fitness.visited);
    s.get("near", c.fitness.near);
    s.get("collinearity", c.fitness.collinearity);
    s.get("oracle_share", c.fitness.oracle_share);
    range(s,
          c.fitness.visited >= 0 && c.fitness.visited <= 1000 && c.fitness.near >= 0 && c.fitness.near <= 1000 &&
              c.fitness.collinearity >= 0 && c.fitness.collinearity <= 1000,
          "fitness: weights must be in [0, 1000] (visited " + number(c.fitness.visited) + ", near " +
              number(c.fitness.near) + ", collinearity " + number(c.fitness.collinearity) + ")");
    range(s, c.fitness.visited + c.fitness.near + c.fitness.collinearity > 0,
          "fitness: visited, near and collinearity are all 0: no run could score");
  });
  section("noise", [&](Table& s) {
    desktop::NoiseConfig& n = c.simulation.noise;
    s.get("enabled", n.enabled);
    s.get("motor_gain_run_sd", n.motor_gain_run_sd);
    s.get("motor_gain_step_sd", n.motor_gain_step_sd);
    s.get("pose_jitter_m", n.pose_jitter_m);
    s.get("heading_jitter_deg", n.heading_jitter_deg);
    s.get("camera_sd_run_spread", n.camera_sd_run_spread);
    range(s, n.motor_gain_run_sd >= 0 && n.motor_gain_step_sd >= 0 && n.pose_jitter_m >= 0 && n.heading_jitter_deg >= 0,
          "noise: deviations must not be negative");
    range(s, n.camera_sd_run_spread >= 0 && n.camera_sd_run_spread <= 1,
          "noise.camera_sd_run_spread: must be in [0, 1] (it is " + number(n.camera_sd_run_spread) + ")");
  });
  section("stages", [&](Table& s) {
    s.get("black_background_from", c.black_background_from);
    s.get("fog_from", c.fog_from);
    s.get("keep_earlier", c.keep_earlier);
    s.get("newest_weight", c.newest_weight);
    s.get("search_from", c.search_from);
    s.get("search_share", c.search_share);
    range(s, c.search_from >= -1,
          "stages.search_from: must be -1 (off) or a generation (it is " + std::to_string(c.search_from) + ")");
    range(s, c.search_share > 0 && c.search_share <= 1,
          "stages.search_share: must be in (0, 1] (it is " + number(c.search_share) + ")");
    range(s, c.newest_weight >= 1 && c.newest_weight <= 100,
          "stages.newest_weight: must be in [1, 100] (it is " + number(c.newest_weight) + ")");
    range(s, c.black_background_from >= 0 && c.fog_from >= c.black_background_from,
          "stages: 0 <= black_background_from <= fog_from is required (the paper's gray, black, black + fog)");
  });
  section("world", [&](Table& s) {
    s.get("file", c.world_file);
    s.get("held_out_file", c.held_out_world_file);
  });
  section("robot", [&](Table& s) {
    s.get("description", c.robot);
    s.get("profile", c.profile);
  });
  c.robot = config::resolve_path(name, c.robot);
  c.profile = config::resolve_path(name, c.profile);
  if (!c.world_file.empty()) c.world_file = config::resolve_path(name, c.world_file);
  if (!c.held_out_world_file.empty()) c.held_out_world_file = config::resolve_path(name, c.held_out_world_file);
  if (!t.ok()) return false;
  t.finish();
  if (!t.ok()) return false;
  if (!c.world_file.empty() && !desktop::load_world(c.world_file, c.world, err)) {
    err = Error{name, 0, 0, "world.file: " + err.to_string()};
    return false;
  }
  c.held_out_world = c.world;
  if (!c.held_out_world_file.empty() && !desktop::load_world(c.held_out_world_file, c.held_out_world, err)) {
    err = Error{name, 0, 0, "world.held_out_file: " + err.to_string()};
    return false;
  }
  return true;
}

bool load_evolution_config(const std::string& path, EvolutionConfig& out, Error& err) {
  std::string text;
  return config::read_config_text(path, text, err) && parse_evolution_config(text, path, out, err);
}

}  // namespace korevo::evolve
