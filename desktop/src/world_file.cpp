// World files: the settings of desktop::WorldConfig as TOML, read strictly
// and written canonically (format_world), so that their hash is the world's
// identity in checkpoints and program provenance.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "korevo/config/provenance.hpp"
#include "korevo/config/toml_table.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

const char* scenario_name(ScenarioKind s) { return s == ScenarioKind::Paper ? "paper" : "search"; }

bool parse_scenario(const std::string& name, ScenarioKind& out) {
  if (name == "paper") out = ScenarioKind::Paper;
  else if (name == "search") out = ScenarioKind::Search;
  else return false;
  return true;
}

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Gray: return "gray";
    case Stage::Black: return "black";
    case Stage::BlackFog: return "black+fog";
  }
  return "?";
}

ViewSettings stage_view(const WorldConfig& c, Stage s) {
  ViewSettings v;
  v.background_gray = s == Stage::Gray ? c.background_gray_medium : c.background_gray_black;
  v.fog = s == Stage::BlackFog;
  v.fog_start_m = c.fog_start_m;
  v.fog_end_m = c.fog_end_m;
  v.camera_noise_sd = c.camera_noise_sd;
  return v;
}

namespace {

constexpr const char* kFormat = "korevo-world 1";

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML: a float, not an integer
  return s;
}

}  // namespace

std::string format_world(const WorldConfig& c) {
  std::ostringstream o;
  auto f = [&](const char* key, double v) { o << key << " = " << number(v) << "\n"; };
  auto i = [&](const char* key, int v) { o << key << " = " << v << "\n"; };
  o << "format = \"" << kFormat << "\"\n";
  o << "scenario = \"" << scenario_name(c.scenario) << "\"\n";
  o << "\n[floor]\n";
  f("size_m", c.floor_size_m);
  i("gray", c.floor_gray);
  o << "\n[spots]\n";
  i("count", c.spot_count);
  f("radius_min_m", c.spot_radius_min_m);
  f("radius_max_m", c.spot_radius_max_m);
  i("gray_min", c.spot_gray_min);
  i("gray_max", c.spot_gray_max);
  o << "\n[line]\n";
  f("width_m", c.line_width_m);
  i("gray", c.line_gray);
  i("control_points", c.line_control_points);
  f("weight_min", c.line_weight_min);
  f("weight_max", c.line_weight_max);
  i("segments", c.segments);
  o << "\n[line.search]\n";
  f("radius_min_m", c.line_radius_min_m);
  f("radius_max_m", c.line_radius_max_m);
  f("sweep_min_deg", c.line_sweep_min_deg);
  f("sweep_max_deg", c.line_sweep_max_deg);
  o << "\n[line.paper]\n";
  f("step_min_m", c.line_step_min_m);
  f("step_max_m", c.line_step_max_m);
  f("turn_max_deg", c.line_turn_max_deg);
  f("start_heading_sd_deg", c.line_start_heading_sd_deg);
  f("start_offset_m", c.line_start_offset_m);
  f("region_m", c.line_region_m);
  o << "\n[start]\n";
  f("sd_m", c.start_sd_m);
  f("clamp_m", c.start_clamp_m);
  o << "\n[background]\n";
  i("gray_medium", c.background_gray_medium);
  i("gray_black", c.background_gray_black);
  o << "\n[fog]\n";
  f("start_m", c.fog_start_m);
  f("end_m", c.fog_end_m);
  o << "\n[camera]\n";
  f("noise_sd", c.camera_noise_sd);
  return o.str();
}

std::string world_hash(const WorldConfig& c) { return config::hash_hex(format_world(c)); }

bool parse_world(const std::string& text, const std::string& name, WorldConfig& out, config::ConfigError& err) {
  using config::Table;
  toml::table root;
  if (!config::parse_text(text, name, root, err)) return false;
  WorldConfig c;
  Table t(name, root, "", err);
  if (!config::check_format(t, kFormat, err, name)) return false;
  std::string scenario = scenario_name(c.scenario);
  t.get("scenario", scenario);
  if (t.ok() && !parse_scenario(scenario, c.scenario))
    t.fail(root.get("scenario")->source(), "scenario: must be \"paper\" or \"search\"");
  auto range = [](Table& s, bool ok, const toml::source_region& at, const std::string& what) {
    if (!ok) s.fail(at, what);
  };
  auto section = [&](Table& parent, const char* key, const std::string& path, auto&& body) {
    if (const toml::table* sub = parent.sub(key, false)) {
      Table s(name, *sub, path, err);
      body(s);
      if (s.ok()) s.finish();
      parent.absorb(s);
    }
  };
  section(t, "floor", "floor", [&](Table& s) {
    s.get("size_m", c.floor_size_m);
    s.get("gray", c.floor_gray);
    range(s, c.floor_size_m >= 1 && c.floor_size_m <= 50, s.source(), "floor.size_m: must be in [1, 50]");
    range(s, c.floor_gray >= 0 && c.floor_gray <= 255, s.source(), "floor.gray: must be in [0, 255]");
  });
  section(t, "spots", "spots", [&](Table& s) {
    s.get("count", c.spot_count);
    s.get("radius_min_m", c.spot_radius_min_m);
    s.get("radius_max_m", c.spot_radius_max_m);
    s.get("gray_min", c.spot_gray_min);
    s.get("gray_max", c.spot_gray_max);
    range(s, c.spot_count >= 0 && c.spot_count <= 10000, s.source(), "spots.count: must be in [0, 10000]");
    range(s, c.spot_radius_min_m > 0 && c.spot_radius_min_m <= c.spot_radius_max_m && c.spot_radius_max_m <= 2,
          s.source(), "spots: 0 < radius_min_m <= radius_max_m <= 2 is required");
    range(s, c.spot_gray_min >= 0 && c.spot_gray_min <= c.spot_gray_max && c.spot_gray_max <= 255, s.source(),
          "spots: 0 <= gray_min <= gray_max <= 255 is required");
  });
  section(t, "line", "line", [&](Table& s) {
    s.get("width_m", c.line_width_m);
    s.get("gray", c.line_gray);
    s.get("control_points", c.line_control_points);
    s.get("weight_min", c.line_weight_min);
    s.get("weight_max", c.line_weight_max);
    s.get("segments", c.segments);
    range(s, c.line_width_m >= 0.002 && c.line_width_m <= 0.5, s.source(), "line.width_m: must be in [0.002, 0.5]");
    range(s, c.line_gray >= 0 && c.line_gray <= 255, s.source(), "line.gray: must be in [0, 255]");
    range(s, c.line_control_points >= 4 && c.line_control_points <= 64, s.source(),
          "line.control_points: must be in [4, 64] (a cubic NURBS)");
    range(s, c.line_weight_min > 0 && c.line_weight_min <= c.line_weight_max && c.line_weight_max <= 100,
          s.source(), "line: 0 < weight_min <= weight_max <= 100 is required");
    range(s, c.segments >= 1 && c.segments <= 10000, s.source(), "line.segments: must be in [1, 10000]");
    section(s, "search", "line.search", [&](Table& q) {
      q.get("radius_min_m", c.line_radius_min_m);
      q.get("radius_max_m", c.line_radius_max_m);
      q.get("sweep_min_deg", c.line_sweep_min_deg);
      q.get("sweep_max_deg", c.line_sweep_max_deg);
      range(q, c.line_radius_min_m >= 0 && c.line_radius_min_m <= c.line_radius_max_m && c.line_radius_max_m <= 25,
            q.source(), "line.search: 0 <= radius_min_m <= radius_max_m <= 25 is required");
      range(q, c.line_sweep_min_deg > 0 && c.line_sweep_min_deg <= c.line_sweep_max_deg &&
                   c.line_sweep_max_deg <= 720,
            q.source(), "line.search: 0 < sweep_min_deg <= sweep_max_deg <= 720 is required");
    });
    section(s, "paper", "line.paper", [&](Table& q) {
      q.get("step_min_m", c.line_step_min_m);
      q.get("step_max_m", c.line_step_max_m);
      q.get("turn_max_deg", c.line_turn_max_deg);
      q.get("start_heading_sd_deg", c.line_start_heading_sd_deg);
      q.get("start_offset_m", c.line_start_offset_m);
      q.get("region_m", c.line_region_m);
      range(q, c.line_step_min_m > 0.01 && c.line_step_min_m <= c.line_step_max_m && c.line_step_max_m <= 10,
            q.source(), "line.paper: 0.01 < step_min_m <= step_max_m <= 10 is required");
      range(q, c.line_turn_max_deg >= 0 && c.line_turn_max_deg <= 180, q.source(),
            "line.paper.turn_max_deg: must be in [0, 180]");
      range(q, c.line_start_heading_sd_deg >= 0 && c.line_start_heading_sd_deg <= 180, q.source(),
            "line.paper.start_heading_sd_deg: must be in [0, 180]");
      range(q, c.line_start_offset_m >= 0 && c.line_start_offset_m <= 1, q.source(),
            "line.paper.start_offset_m: must be in [0, 1]");
      range(q, c.line_region_m > 0 && c.line_region_m <= 25, q.source(), "line.paper.region_m: must be in (0, 25]");
    });
  });
  section(t, "start", "start", [&](Table& s) {
    s.get("sd_m", c.start_sd_m);
    s.get("clamp_m", c.start_clamp_m);
    range(s, c.start_sd_m >= 0 && c.start_sd_m <= 10 && c.start_clamp_m >= 0 && c.start_clamp_m <= 25, s.source(),
          "start: sd_m in [0, 10] and clamp_m in [0, 25] are required");
  });
  section(t, "background", "background", [&](Table& s) {
    s.get("gray_medium", c.background_gray_medium);
    s.get("gray_black", c.background_gray_black);
    range(s, c.background_gray_medium >= 0 && c.background_gray_medium <= 255 && c.background_gray_black >= 0 &&
                 c.background_gray_black <= 255,
          s.source(), "background: gray levels must be in [0, 255]");
  });
  section(t, "fog", "fog", [&](Table& s) {
    s.get("start_m", c.fog_start_m);
    s.get("end_m", c.fog_end_m);
    range(s, c.fog_start_m >= 0 && c.fog_start_m < c.fog_end_m && c.fog_end_m <= 100, s.source(),
          "fog: 0 <= start_m < end_m <= 100 is required");
  });
  section(t, "camera", "camera", [&](Table& s) {
    s.get("noise_sd", c.camera_noise_sd);
    range(s, c.camera_noise_sd >= 0 && c.camera_noise_sd <= 64, s.source(), "camera.noise_sd: must be in [0, 64]");
  });
  if (!t.ok()) return false;
  t.finish();
  if (!t.ok()) return false;
  // The floor must hold the start region and the lines' reach.
  const double half = c.floor_size_m / 2;
  if (c.start_clamp_m >= half) {
    err.message = name + ": start.clamp_m must be under half the floor's size (" + number(half) + " m)";
    return false;
  }
  out = c;
  return true;
}

bool load_world(const std::string& path, WorldConfig& out, config::ConfigError& err) {
  std::string text;
  return config::read_config_text(path, text, err) && parse_world(text, path, out, err);
}

}  // namespace korevo::desktop
