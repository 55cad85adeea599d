#pragma once
// The line-following world of the seed paper (section 3): a 5 m x 5 m clear
// gray floor with darker gray spots, a black NURBS line around the centre
// divided into segments of equal arc length, and a uniform background
// outside. Generated from a seed; the generator is written down in
// docs/simulation.md.
#include <cstdint>
#include <string>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/core/random.hpp"
#include "korevo/core/gray_file.hpp"
#include "korevo/desktop/nurbs.hpp"
#include "korevo/desktop/view_camera.hpp"

namespace korevo::desktop {

// Where lines lie and where robots start (docs/simulation.md, "Scenarios").
//   paper:  the seed paper's task: the line begins where the robot starts,
//           "mostly around the center of the scene", and wanders through the
//           centre region; a robot that follows it from its first frame can
//           visit it all in 20 s.
//   search: the robot starts near the centre and the line lies on a ring
//           0.8-1.8 m around it: the robot must find the line first.
enum class ScenarioKind : std::uint8_t { Paper, Search };
const char* scenario_name(ScenarioKind s);
bool parse_scenario(const std::string& name, ScenarioKind& out);

// The world's settings, each with its default and meaning: what a world
// file (configs/worlds/*.toml, docs/simulation.md) sets. Every command that
// builds a world takes them from one file, and their hash (world_hash) is
// part of a run's identity.
struct WorldConfig {
  ScenarioKind scenario = ScenarioKind::Paper;
  // [floor]
  double floor_size_m = 5.0;  // the floor is a square centred on the origin
  int floor_gray = 200;       // clear gray floor
  // [spots]
  int spot_count = 60;  // darker gray spots, uniformly placed on the floor
  double spot_radius_min_m = 0.05, spot_radius_max_m = 0.25;
  int spot_gray_min = 150, spot_gray_max = 185;
  // [line]
  double line_width_m = 0.02;  // black tape
  int line_gray = 20;
  double line_weight_min = 0.5, line_weight_max = 2.0;
  int segments = 200;  // the paper's 200 fragments of equal length
  // [line.search] control points on a noisy arc around the centre
  int line_ring_control_points = 7;                           // cubic NURBS
  double line_radius_min_m = 0.8, line_radius_max_m = 1.8;    // control points' distance from the centre
  double line_sweep_min_deg = 240, line_sweep_max_deg = 330;  // angle the control points span around the centre
  // [line.paper] control points by a random walk from the robot's start.
  // Ten points of 0.65-0.95 m make a line a 20 s run cannot cover: the
  // oracle visits 0.80-0.92 of it, as the paper's lines (docs/simulation.md).
  int line_walk_control_points = 10;                      // cubic NURBS
  double line_step_min_m = 0.65, line_step_max_m = 0.95;  // between consecutive control points
  double line_turn_max_deg = 45;          // the walk's heading changes by up to this much at each control point
  double line_start_heading_sd_deg = 10;  // the line's first direction against the robot's heading
  double line_start_offset_m = 0.03;      // the line's first point this far from the robot's centre, at most
  double line_region_m = 1.6;             // the walk turns back towards the centre beyond this distance
  // 0: the line begins at the robot (the paper's). From 2: a second walk of
  // this many control points (the start's among them) leaves the start the
  // other way, and the line runs from its end through the start to the
  // first walk's end; the robot faces either walk with even odds, so that a
  // follower meets the line's middle, as a robot that finds a line does.
  int line_walk_back_control_points = 0;
  // [start] each coordinate normal around the centre, clamped; heading uniform
  double start_sd_m = 0.3, start_clamp_m = 0.75;
  // [background] outside the floor
  int background_gray_medium = 128;  // the first stage
  int background_gray_black = 0;     // later stages (the real scene)
  // [fog] linear blend towards the background with depth (figure 4)
  double fog_start_m = 0.2;  // no blending nearer
  double fog_end_m = 2.5;    // only the background from here
  // [camera]
  double camera_noise_sd = 2.0;  // gray levels a pixel, when the noise envelope is on
};

// The settings as a world file's text (format "korevo-world 2"): every key,
// in a fixed order and notation, so the text is the settings' identity
// (keys added later are written only when they are not off, so that the
// worlds that do not use them keep their identity).
std::string format_world(const WorldConfig& c);
// FNV-1a of format_world: equal settings, equal hash, whatever the file's
// comments or order.
std::string world_hash(const WorldConfig& c);
// Reads a world file strictly: an unknown, ill-typed or out-of-range key is
// refused with file:line:column and its key path. Keys left out keep their
// defaults.
bool load_world(const std::string& path, WorldConfig& out, Error& err);
bool parse_world(const std::string& text, const std::string& source_name, WorldConfig& out, Error& err);

// What the camera sees in each stage of the paper's incremental realism
// (section 3.1): gray background, black background, black with fog.
enum class Stage : std::uint8_t { Gray, Black, BlackFog };
inline constexpr Stage kStages[] = {Stage::Gray, Stage::Black, Stage::BlackFog};
const char* stage_name(Stage s);  // "gray", "black", "black+fog"
ViewSettings stage_view(const WorldConfig& c, Stage s);

struct Spot {
  Vec2 centre;
  double radius;
  int gray;
};

struct World {
  NurbsCurve line;
  std::vector<double> segment_u;  // segments + 1 parameters: segment k spans [u_k, u_k+1]
  std::vector<Vec2> polyline;     // the line sampled densely (8 points a segment), for rasterising
  std::vector<Spot> spots;
  WorldConfig config;
  std::uint64_t seed = 0;
};

// A normal deviate (Box-Muller; one per call).
double gaussian(Rng& rng);

// The line and spots of a world. The paper scenario's line begins at the
// robot's start, so it needs it; the search scenario ignores it.
World generate_world(std::uint64_t seed, const WorldConfig& config = {}, const Pose& start = {});

// The floor as seen from above (spots and an antialiased line), `pixels_per_m`
// resolution, row 0 at y = +size/2 (north up), column 0 at x = -size/2: the
// image to project onto the lab floor.
GrayImage render_floor(const World& world, double pixels_per_m);

}  // namespace korevo::desktop
