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
  if (name == "paper")
    out = ScenarioKind::Paper;
  else if (name == "search")
    out = ScenarioKind::Search;
  else
    return false;
  return true;
}

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Gray:
      return "gray";
    case Stage::Black:
      return "black";
    case Stage::BlackFog:
      return "black+fog";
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

// Format 2 gave each scenario its own count of control points; a format 1
// file's [line].control_points is read as both.
constexpr const char* kFormat = "korevo-world 2";
constexpr const char* kFormat1 = "korevo-world 1";

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML: a float, not an integer
  return s;
}

// A value as a message quotes it (0.1, 1e-300).
std::string shown(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

// Every key of a world file, in the canonical order of format_world (which
// is the world's hash: the order must not change), with its member of
// WorldConfig. The reader takes the same table; the ranges are checked per
// section below.
namespace {
struct WorldKey {
  const char* section;
  const char* key;
  double WorldConfig::*real;
  int WorldConfig::*whole;
  bool omitted_at_zero = false;  // a later key: left out of the text at 0 (off)
};
constexpr WorldKey kWorldKeys[] = {
    {"floor", "size_m", &WorldConfig::floor_size_m, nullptr},
    {"floor", "gray", nullptr, &WorldConfig::floor_gray},
    {"spots", "count", nullptr, &WorldConfig::spot_count},
    {"spots", "radius_min_m", &WorldConfig::spot_radius_min_m, nullptr},
    {"spots", "radius_max_m", &WorldConfig::spot_radius_max_m, nullptr},
    {"spots", "gray_min", nullptr, &WorldConfig::spot_gray_min},
    {"spots", "gray_max", nullptr, &WorldConfig::spot_gray_max},
    {"line", "width_m", &WorldConfig::line_width_m, nullptr},
    {"line", "gray", nullptr, &WorldConfig::line_gray},
    {"line", "weight_min", &WorldConfig::line_weight_min, nullptr},
    {"line", "weight_max", &WorldConfig::line_weight_max, nullptr},
    {"line", "segments", nullptr, &WorldConfig::segments},
    {"line.search", "control_points", nullptr, &WorldConfig::line_ring_control_points},
    {"line.search", "radius_min_m", &WorldConfig::line_radius_min_m, nullptr},
    {"line.search", "radius_max_m", &WorldConfig::line_radius_max_m, nullptr},
    {"line.search", "sweep_min_deg", &WorldConfig::line_sweep_min_deg, nullptr},
    {"line.search", "sweep_max_deg", &WorldConfig::line_sweep_max_deg, nullptr},
    {"line.paper", "control_points", nullptr, &WorldConfig::line_walk_control_points},
    {"line.paper", "step_min_m", &WorldConfig::line_step_min_m, nullptr},
    {"line.paper", "step_max_m", &WorldConfig::line_step_max_m, nullptr},
    {"line.paper", "turn_max_deg", &WorldConfig::line_turn_max_deg, nullptr},
    {"line.paper", "start_heading_sd_deg", &WorldConfig::line_start_heading_sd_deg, nullptr},
    {"line.paper", "start_offset_m", &WorldConfig::line_start_offset_m, nullptr},
    {"line.paper", "region_m", &WorldConfig::line_region_m, nullptr},
    {"line.paper", "back_control_points", nullptr, &WorldConfig::line_walk_back_control_points, true},
    {"start", "sd_m", &WorldConfig::start_sd_m, nullptr},
    {"start", "clamp_m", &WorldConfig::start_clamp_m, nullptr},
    {"background", "gray_medium", nullptr, &WorldConfig::background_gray_medium},
    {"background", "gray_black", nullptr, &WorldConfig::background_gray_black},
    {"fog", "start_m", &WorldConfig::fog_start_m, nullptr},
    {"fog", "end_m", &WorldConfig::fog_end_m, nullptr},
    {"camera", "noise_sd", &WorldConfig::camera_noise_sd, nullptr},
};
}  // namespace

std::string format_world(const WorldConfig& c) {
  std::ostringstream o;
  o << "format = \"" << kFormat << "\"\n";
  o << "scenario = \"" << scenario_name(c.scenario) << "\"\n";
  std::string section;
  for (const WorldKey& k : kWorldKeys) {
    if (k.omitted_at_zero && (k.real ? c.*k.real == 0 : c.*k.whole == 0)) continue;
    if (section != k.section) section = k.section, o << "\n[" << section << "]\n";
    o << k.key << " = ";
    if (k.real)
      o << number(c.*k.real) << "\n";
    else
      o << c.*k.whole << "\n";
  }
  return o.str();
}

std::string world_hash(const WorldConfig& c) { return config::hash_hex(format_world(c)); }

bool parse_world(const std::string& text, const std::string& name, WorldConfig& out, Error& err) {
  using config::Table;
  toml::table root;
  if (!config::parse_text(text, name, root, err)) return false;
  WorldConfig c;
  Table t(name, root, "", err);
  std::string format;
  t.get("format", format, true);
  if (!t.ok()) return false;
  const bool format1 = format == kFormat1;
  if (!format1 && format != kFormat) {
    t.check("format", false,
            "is '" + text_excerpt(format) + "', expected '" + kFormat + "' (or '" + kFormat1 + "', also read)");
    return false;
  }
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
      for (const WorldKey& k : kWorldKeys) {
        if (path != k.section) continue;
        if (k.real)
          s.get(k.key, c.*k.real);
        else
          s.get(k.key, c.*k.whole);
      }
      body(s);
      if (s.ok()) s.finish();
      parent.absorb(s);
    }
  };
  section(t, "floor", "floor", [&](Table& s) {
    // The floor's texture grows with its area: 20 m takes 0.6 GB in an assessment, 50 m took 3.4.
    range(s, c.floor_size_m >= 1 && c.floor_size_m <= 20, s.source(),
          "floor.size_m: must be in [1, 20] (it is " + shown(c.floor_size_m) + ")");
    range(s, c.floor_gray >= 0 && c.floor_gray <= 255, s.source(),
          "floor.gray: must be in [0, 255] (it is " + shown(c.floor_gray) + ")");
  });
  section(t, "spots", "spots", [&](Table& s) {
    range(s, c.spot_count >= 0 && c.spot_count <= 10000, s.source(),
          "spots.count: must be in [0, 10000] (it is " + shown(c.spot_count) + ")");
    // Drawing the spots costs their count times their area: 10000 of 0.5 m, 12 s a line.
    range(s, c.spot_radius_min_m > 0 && c.spot_radius_min_m <= c.spot_radius_max_m && c.spot_radius_max_m <= 0.5,
          s.source(),
          "spots: 0 < radius_min_m <= radius_max_m <= 0.5 is required (radius_min_m " + shown(c.spot_radius_min_m) +
              ", radius_max_m " + shown(c.spot_radius_max_m) + ")");
    range(s, c.spot_gray_min >= 0 && c.spot_gray_min <= c.spot_gray_max && c.spot_gray_max <= 255, s.source(),
          "spots: 0 <= gray_min <= gray_max <= 255 is required (gray_min " + std::to_string(c.spot_gray_min) +
              ", gray_max " + std::to_string(c.spot_gray_max) + ")");
  });
  section(t, "line", "line", [&](Table& s) {
    range(s, c.line_width_m >= 0.002 && c.line_width_m <= 0.5, s.source(),
          "line.width_m: must be in [0.002, 0.5] (it is " + shown(c.line_width_m) + ")");
    range(s, c.line_gray >= 0 && c.line_gray <= 255, s.source(),
          "line.gray: must be in [0, 255] (it is " + shown(c.line_gray) + ")");
    if (format1) {
      int both = c.line_ring_control_points;
      s.get("control_points", both);
      range(s, both >= 4 && both <= 64, s.source(),
            "line.control_points: must be in [4, 64] (a cubic NURBS) (it is " + shown(both) + ")");
      c.line_ring_control_points = c.line_walk_control_points = both;
    }
    range(s, c.line_weight_min > 0 && c.line_weight_min <= c.line_weight_max && c.line_weight_max <= 100, s.source(),
          "line: 0 < weight_min <= weight_max <= 100 is required (weight_min " + shown(c.line_weight_min) +
              ", weight_max " + shown(c.line_weight_max) + ")");
    // Fewer than 10 and a run that crosses the line anywhere scores most of it.
    range(s, c.segments >= 10 && c.segments <= 10000, s.source(),
          "line.segments: must be in [10, 10000] (it is " + std::to_string(c.segments) + ")");
    section(s, "search", "line.search", [&](Table& q) {
      range(q, c.line_ring_control_points >= 4 && c.line_ring_control_points <= 64, q.source(),
            "line.search.control_points: must be in [4, 64] (a cubic NURBS) (it is " +
                shown(c.line_ring_control_points) + ")");
      // A ring of radius 0 is a line of no length at the robot's start.
      range(q, c.line_radius_min_m >= 0.1 && c.line_radius_min_m <= c.line_radius_max_m && c.line_radius_max_m <= 25,
            q.source(),
            "line.search: 0.1 <= radius_min_m <= radius_max_m <= 25 is required (radius_min_m " +
                shown(c.line_radius_min_m) + ", radius_max_m " + shown(c.line_radius_max_m) + ")");
      range(q, c.line_sweep_min_deg > 0 && c.line_sweep_min_deg <= c.line_sweep_max_deg && c.line_sweep_max_deg <= 720,
            q.source(),
            "line.search: 0 < sweep_min_deg <= sweep_max_deg <= 720 is required (sweep_min_deg " +
                shown(c.line_sweep_min_deg) + ", sweep_max_deg " + shown(c.line_sweep_max_deg) + ")");
    });
    section(s, "paper", "line.paper", [&](Table& q) {
      range(q, c.line_walk_control_points >= 4 && c.line_walk_control_points <= 64, q.source(),
            "line.paper.control_points: must be in [4, 64] (a cubic NURBS) (it is " +
                shown(c.line_walk_control_points) + ")");
      range(q, c.line_step_min_m > 0.01 && c.line_step_min_m <= c.line_step_max_m && c.line_step_max_m <= 10,
            q.source(),
            "line.paper: 0.01 < step_min_m <= step_max_m <= 10 is required (step_min_m " + shown(c.line_step_min_m) +
                ", step_max_m " + shown(c.line_step_max_m) + ")");
      range(q, c.line_turn_max_deg >= 0 && c.line_turn_max_deg <= 180, q.source(),
            "line.paper.turn_max_deg: must be in [0, 180] (it is " + shown(c.line_turn_max_deg) + ")");
      range(q, c.line_start_heading_sd_deg >= 0 && c.line_start_heading_sd_deg <= 180, q.source(),
            "line.paper.start_heading_sd_deg: must be in [0, 180] (it is " + shown(c.line_start_heading_sd_deg) + ")");
      range(q, c.line_start_offset_m >= 0 && c.line_start_offset_m <= 1, q.source(),
            "line.paper.start_offset_m: must be in [0, 1] (it is " + shown(c.line_start_offset_m) + ")");
      range(q, c.line_region_m > 0 && c.line_region_m <= 25, q.source(),
            "line.paper.region_m: must be in (0, 25] (it is " + shown(c.line_region_m) + ")");
      range(q,
            c.line_walk_back_control_points == 0 ||
                (c.line_walk_back_control_points >= 2 && c.line_walk_back_control_points <= 64),
            q.source(),
            "line.paper.back_control_points: must be 0 (off) or in [2, 64] (it is " +
                shown(c.line_walk_back_control_points) + ")");
    });
  });
  section(t, "start", "start", [&](Table& s) {
    range(s, c.start_sd_m >= 0 && c.start_sd_m <= 10 && c.start_clamp_m >= 0 && c.start_clamp_m <= 25, s.source(),
          "start: sd_m in [0, 10] and clamp_m in [0, 25] are required (sd_m " + shown(c.start_sd_m) + ", clamp_m " +
              shown(c.start_clamp_m) + ")");
  });
  section(t, "background", "background", [&](Table& s) {
    range(s,
          c.background_gray_medium >= 0 && c.background_gray_medium <= 255 && c.background_gray_black >= 0 &&
              c.background_gray_black <= 255,
          s.source(),
          "background: gray levels must be in [0, 255] (gray_medium " + std::to_string(c.background_gray_medium) +
              ", gray_black " + std::to_string(c.background_gray_black) + ")");
  });
  section(t, "fog", "fog", [&](Table& s) {
    range(s, c.fog_start_m >= 0 && c.fog_start_m < c.fog_end_m && c.fog_end_m <= 100, s.source(),
          "fog: 0 <= start_m < end_m <= 100 is required (start_m " + shown(c.fog_start_m) + ", end_m " +
              shown(c.fog_end_m) + ")");
  });
  section(t, "camera", "camera", [&](Table& s) {
    range(s, c.camera_noise_sd >= 0 && c.camera_noise_sd <= 64, s.source(),
          "camera.noise_sd: must be in [0, 64] (it is " + shown(c.camera_noise_sd) + ")");
  });
  if (!t.ok()) return false;
  t.finish();
  if (!t.ok()) return false;
  // The floor must hold the start region and the lines' reach.
  const double half = c.floor_size_m / 2;
  if (c.start_clamp_m >= half) {
    err = Error{name, 0, 0, "start.clamp_m: must be under half the floor's size (" + number(half) + " m)"};
    return false;
  }
  out = c;
  return true;
}

bool load_world(const std::string& path, WorldConfig& out, Error& err) {
  std::string text;
  return config::read_config_text(path, text, err) && parse_world(text, path, out, err);
}

}  // namespace korevo::desktop
