#include "korevo/evolve/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "korevo/files/file_read.hpp"
#include "korevo/files/file_write.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/core/program_text.hpp"

namespace korevo::evolve {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "korevo-checkpoint 1";
constexpr std::size_t kMaxCheckpointBytes = std::size_t{1} << 30;

bool fail(Error& err, const std::string& what) {
  err = Error{"", 0, 0, what};
  return false;
}

json stats_json(const GenerationStats& g) {
  return json{{"generation", g.generation},
              {"stage", g.stage},
              {"best", g.best},
              {"mean", g.mean},
              {"sd", g.sd},
              {"best_visited", g.best_visited},
              {"mean_depth", g.mean_depth},
              {"max_depth", g.max_depth},
              {"mean_size", g.mean_size},
              {"max_size", g.max_size},
              {"evaluations", g.evaluations},
              {"failures", g.failures},
              {"wall_s", g.wall_s},
              {"children_mean", g.children_mean}};
}

GenerationStats stats_from(const json& j) {
  GenerationStats g;
  g.generation = j.at("generation").get<int>();
  g.stage = j.at("stage").get<std::string>();
  g.best = j.at("best").get<double>();
  g.mean = j.at("mean").get<double>();
  g.sd = j.at("sd").get<double>();
  g.best_visited = j.at("best_visited").get<double>();
  g.mean_depth = j.at("mean_depth").get<double>();
  g.max_depth = j.at("max_depth").get<int>();
  g.mean_size = j.at("mean_size").get<double>();
  g.max_size = j.at("max_size").get<int>();
  g.evaluations = j.at("evaluations").get<long>();
  g.failures = j.at("failures").get<int>();
  g.wall_s = j.at("wall_s").get<double>();
  if (j.contains("children_mean")) g.children_mean = j.at("children_mean").get<double>();  // later checkpoints
  return g;
}

}  // namespace

bool save_checkpoint(const std::string& dir, const EvolutionState& s, const CheckpointMeta& meta, Error& err) {
  // A non-finite number would be stored as null and make every later resume
  // fail: refused here, with the last checkpoint left as it was.
  auto finite = [](double v) { return std::isfinite(v); };
  for (const HallOfFameEntry& e : s.hall_of_fame)
    if (!finite(e.fitness) || !finite(e.visited))
      return fail(err, "the hall of fame's entry of generation " + std::to_string(e.generation) +
                           " has a non-finite fitness; the last checkpoint is kept");
  for (std::size_t i = 0; i < s.population.size(); ++i)
    if (!finite(s.fitness[i]) || !finite(s.visited[i]) ||
        (i < s.cases.size() && !std::all_of(s.cases[i].begin(), s.cases[i].end(), finite)))
      return fail(err, "generation " + std::to_string(s.generation) + ": individual " + std::to_string(i) +
                           " has a non-finite fitness; the checkpoint of generation " +
                           std::to_string(s.generation - 1) + " is kept");
  for (const GenerationStats& g : s.stats)
    if (!finite(g.best) || !finite(g.mean) || !finite(g.sd) || !finite(g.best_visited) || !finite(g.mean_depth) ||
        !finite(g.mean_size) || !finite(g.wall_s) || !finite(g.children_mean))
      return fail(
          err, "generation " + std::to_string(g.generation) + ": non-finite statistics; the last checkpoint is kept");
  json body;
  body["format"] = kFormat;
  body["korevo"] = meta.korevo_version;
  body["config"] = meta.config_text;
  body["config_name"] = meta.config_name;
  body["seed"] = meta.seed;
  body["profile"] = meta.profile;
  body["robot_hash"] = meta.robot_hash;
  body["profile_hash"] = meta.profile_hash;
  body["world_hash"] = meta.world_hash;
  if (!meta.held_out_world_hash.empty()) body["held_out_world_hash"] = meta.held_out_world_hash;
  body["generations"] = meta.generations;
  body["generation"] = s.generation;
  body["evaluations"] = s.evaluations;
  json pop = json::array();
  for (std::size_t i = 0; i < s.population.size(); ++i) {
    json ind = {{"program", format_expression(s.population[i])}, {"fitness", s.fitness[i]}, {"visited", s.visited[i]}};
    if (i < s.cases.size() && !s.cases[i].empty()) ind["cases"] = s.cases[i];
    pop.push_back(ind);
  }
  body["population"] = pop;
  if (!s.hall_of_fame.empty()) {
    json hall = json::array();
    for (const HallOfFameEntry& e : s.hall_of_fame)
      hall.push_back({{"program", format_expression(e.program)},
                      {"generation", e.generation},
                      {"fitness", e.fitness},
                      {"visited", e.visited}});
    body["hall_of_fame"] = hall;
  }
  json stats = json::array();
  for (const GenerationStats& g : s.stats) stats.push_back(stats_json(g));
  body["stats"] = stats;
  const std::string text = body.dump();
  json whole = body;
  whole["checksum"] = config::hash_hex(text);
  const std::string file = whole.dump(1) + "\n";
  // Read back before it replaces the last one: what cannot be resumed from
  // is never written.
  EvolutionState again;
  CheckpointMeta again_meta;
  if (!parse_checkpoint(file, dir + "/" + kCheckpointFile, again, again_meta, err))
    return fail(err, "the new checkpoint would not read back (" + err.to_string() + "); the last one is kept");
  return files::write_file(dir + "/" + kCheckpointFile, file, err);
}

bool load_checkpoint(const std::string& path, EvolutionState& s, CheckpointMeta& meta, Error& err) {
  std::string text;
  return files::read_file_bounded(path, kMaxCheckpointBytes, "a checkpoint", text, err) &&
         parse_checkpoint(text, path, s, meta, err);
}

bool parse_checkpoint(const std::string& text, const std::string& path, EvolutionState& s, CheckpointMeta& meta,
                      Error& err) {
  json whole = json::parse(text, nullptr, false);
  if (whole.is_discarded() || !whole.is_object()) return fail(err, path + ": not valid JSON (damaged or truncated)");
  try {
    if (whole.value("format", std::string()) != kFormat)
      return fail(err, path + ": format is not '" + std::string(kFormat) + "'");
    const std::string checksum = whole.at("checksum").get<std::string>();
    json body = whole;
    body.erase("checksum");
    if (config::hash_hex(body.dump()) != checksum) return fail(err, path + ": checksum mismatch (the file is damaged)");
    EvolutionState r;
    CheckpointMeta m;
    m.config_text = body.at("config").get<std::string>();
    m.config_name = body.at("config_name").get<std::string>();
    if (!body.at("seed").is_number_unsigned()) return fail(err, path + ": seed: not a non-negative integer");
    m.seed = body.at("seed").get<std::uint64_t>();
    m.profile = body.at("profile").get<std::string>();
    m.robot_hash = body.at("robot_hash").get<std::string>();
    m.profile_hash = body.at("profile_hash").get<std::string>();
    m.world_hash = body.value("world_hash", std::string());                    // empty: a run from before world files
    m.held_out_world_hash = body.value("held_out_world_hash", std::string());  // empty: held out in its own world
    m.generations = body.value("generations", -1);
    m.korevo_version = body.at("korevo").get<std::string>();
    r.generation = body.at("generation").get<int>();
    r.evaluations = body.at("evaluations").get<long>();
    int k = 0;
    for (const json& ind : body.at("population")) {
      Program p;
      Error le;
      if (!parse_expression(ind.at("program").get<std::string>(), p, le, "program"))
        return fail(err, path + ": population[" + std::to_string(k) + "]: " + le.to_string());
      r.population.push_back(p);
      r.fitness.push_back(ind.at("fitness").get<double>());
      r.visited.push_back(ind.at("visited").get<double>());
      r.cases.push_back(ind.contains("cases") ? ind.at("cases").get<std::vector<double>>() : std::vector<double>{});
      ++k;
    }
    if (body.contains("hall_of_fame")) {  // runs with evaluation.hall_of_fame
      k = 0;
      for (const json& e : body.at("hall_of_fame")) {
        HallOfFameEntry h;
        Error le;
        if (!parse_expression(e.at("program").get<std::string>(), h.program, le, "program"))
          return fail(err, path + ": hall_of_fame[" + std::to_string(k) + "]: " + le.to_string());
        h.generation = e.at("generation").get<int>();
        h.fitness = e.at("fitness").get<double>();
        h.visited = e.at("visited").get<double>();
        if (h.generation < 0 || h.generation > r.generation)
          return fail(err, path + ": hall_of_fame[" + std::to_string(k) + "]: generation " +
                               std::to_string(h.generation) + " is not one of the run's");
        r.hall_of_fame.push_back(h);
        ++k;
      }
    }
    for (const json& g : body.at("stats")) r.stats.push_back(stats_from(g));
    if (r.population.empty() || r.generation < 0 || static_cast<int>(r.stats.size()) != r.generation + 1)
      return fail(err, path + ": inconsistent (population, generation and statistics disagree)");
    s = std::move(r);
    meta = std::move(m);
  } catch (const json::exception& e) {
    return fail(err, path + ": " + e.what());
  }
  return true;
}

}  // namespace korevo::evolve
