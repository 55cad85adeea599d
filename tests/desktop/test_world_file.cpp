// World files: the committed worlds load, the paper world is the built-in
// default, the text is canonical (same settings, same hash), bad input is
// refused naming the key; the two scenarios place the line as documented;
// the line domains cannot share a seed.
#include <gtest/gtest.h>

#include <cmath>

#include "korevo/desktop/run.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {
namespace {

const std::string kSource = KOREVO_SOURCE_DIR;

WorldConfig load_ok(const std::string& path) {
  WorldConfig c;
  Error err;
  EXPECT_TRUE(load_world(path, c, err)) << err.to_string();
  return c;
}

std::string refusal(const std::string& text) {
  WorldConfig c;
  Error err;
  EXPECT_FALSE(parse_world(text, "w.toml", c, err)) << text;
  return err.to_string();
}

TEST(WorldFile, PaperWorldIsTheBuiltInDefault) {
  const WorldConfig paper = load_ok(kSource + "/configs/worlds/paper.toml");
  EXPECT_EQ(world_hash(paper), world_hash(WorldConfig{}));
  EXPECT_EQ(format_world(paper), format_world(WorldConfig{}));
  // The canonical text is the world's identity in every checkpoint and
  // evolved program (docs/results/*): it must not change silently.
  EXPECT_EQ(world_hash(WorldConfig{}), "013f7e0af1120515");
}

// Format 1 had one count of control points for both scenarios; format 2
// gives each its own, and a format 2 file may not use the old key.
TEST(WorldFile, FormatOneIsReadWithItsControlPointsForBothScenarios) {
  WorldConfig c;
  Error err;
  ASSERT_TRUE(parse_world("format = \"korevo-world 1\"\n[line]\ncontrol_points = 7\n", "old.toml", c, err))
      << err.to_string();
  EXPECT_EQ(c.line_ring_control_points, 7);
  EXPECT_EQ(c.line_walk_control_points, 7);
  EXPECT_EQ(c.line_step_min_m, WorldConfig{}.line_step_min_m);
  EXPECT_NE(refusal("format = \"korevo-world 1\"\n[line]\ncontrol_points = 3\n")
                .find("line.control_points: must be in [4, 64] (a cubic NURBS) (it is 3)"),
            std::string::npos);
  EXPECT_NE(
      refusal("format = \"korevo-world 2\"\n[line]\ncontrol_points = 7\n").find("line.control_points: unknown key"),
      std::string::npos);
  ASSERT_TRUE(
      parse_world("format = \"korevo-world 2\"\n[line.paper]\ncontrol_points = 5\n[line.search]\ncontrol_points = 9\n",
                  "new.toml", c, err))
      << err.to_string();
  EXPECT_EQ(c.line_walk_control_points, 5);
  EXPECT_EQ(c.line_ring_control_points, 9);
  EXPECT_NE(refusal("format = \"korevo-world 2\"\n[line.search]\ncontrol_points = 65\n")
                .find("line.search.control_points: must be in [4, 64] (a cubic NURBS) (it is 65)"),
            std::string::npos);
}

TEST(WorldFile, SearchWorldDiffersOnlyInItsScenario) {
  WorldConfig search = load_ok(kSource + "/configs/worlds/search.toml");
  EXPECT_EQ(search.scenario, ScenarioKind::Search);
  EXPECT_NE(world_hash(search), world_hash(WorldConfig{}));
  search.scenario = ScenarioKind::Paper;
  EXPECT_EQ(world_hash(search), world_hash(WorldConfig{}));
}

TEST(WorldFile, CanonicalTextRoundTrips) {
  WorldConfig c;
  c.scenario = ScenarioKind::Search;
  c.fog_end_m = 3.75;
  c.spot_count = 12;
  c.camera_noise_sd = 0.1;
  WorldConfig back;
  Error err;
  ASSERT_TRUE(parse_world(format_world(c), "canonical", back, err)) << err.to_string();
  EXPECT_EQ(format_world(back), format_world(c));
  EXPECT_EQ(back.fog_end_m, 3.75);
  // A key left out keeps its default; comments and order do not matter.
  ASSERT_TRUE(parse_world("format = \"korevo-world 2\"\n[fog]\nend_m = 3.75 # later\n", "short", back, err))
      << err.to_string();
  EXPECT_EQ(back.fog_end_m, 3.75);
  EXPECT_EQ(back.floor_gray, WorldConfig{}.floor_gray);
  // A later key is written only when it is on, so that other worlds keep their hash.
  EXPECT_EQ(format_world(WorldConfig{}).find("back_control_points"), std::string::npos);
  c.line_walk_back_control_points = 3;
  ASSERT_TRUE(parse_world(format_world(c), "canonical", back, err)) << err.to_string();
  EXPECT_EQ(back.line_walk_back_control_points, 3);
  EXPECT_NE(world_hash(back), world_hash(WorldConfig{}));
}

TEST(WorldFile, BadInputIsRefusedNamingTheKey) {
  const std::string head = "format = \"korevo-world 2\"\n";
  EXPECT_NE(refusal(head + "[fog]\nstart_m = 3.0\nend_m = 2.0\n").find("fog"), std::string::npos);
  EXPECT_NE(refusal(head + "[floor]\ngray = 300\n").find("floor.gray"), std::string::npos);
  EXPECT_NE(refusal(head + "[line]\nwidht_m = 0.02\n").find("line.widht_m: unknown key"), std::string::npos);
  EXPECT_NE(refusal(head + "[line.paper]\nturn_max_deg = \"45\"\n").find("line.paper.turn_max_deg: expected a number"),
            std::string::npos);
  EXPECT_NE(refusal(head + "scenario = \"ring\"\n").find("scenario"), std::string::npos);
  EXPECT_NE(
      refusal("format = \"korevo-evolution 1\"\n").find("expected 'korevo-world 2' (or 'korevo-world 1', also read)"),
      std::string::npos);
  EXPECT_NE(refusal(head + "[fog\n").find("w.toml:"), std::string::npos);
  EXPECT_NE(refusal(head + "[start]\nclamp_m = 3.0\n").find("start.clamp_m"), std::string::npos);
  // The error names the file, line and column.
  EXPECT_EQ(refusal(head + "\n[floor]\ngray = -1\n").rfind("w.toml:3:", 0), 0u);
}

// Ranges that would admit a degenerate world are refused with the value
// given: a line of one segment (crossing it anywhere scores it all), a
// search ring of radius 0 (a line of no length at the start).
TEST(WorldFile, DegenerateWorldsAreRefusedWithTheirValues) {
  const std::string head = "format = \"korevo-world 2\"\n";
  EXPECT_NE(refusal(head + "[line]\nsegments = 1\n").find("line.segments: must be in [10, 10000] (it is 1)"),
            std::string::npos);
  EXPECT_NE(refusal(head + "[line]\nsegments = 10001\n").find("(it is 10001)"), std::string::npos);
  EXPECT_NE(refusal(head + "[line.paper]\nback_control_points = 1\n")
                .find("line.paper.back_control_points: must be 0 (off) or in [2, 64] (it is 1)"),
            std::string::npos);
  EXPECT_NE(refusal(head + "[line.search]\nradius_min_m = 0.0\nradius_max_m = 0.0\n")
                .find("0.1 <= radius_min_m <= radius_max_m <= 25 is required (radius_min_m 0, radius_max_m 0)"),
            std::string::npos);
  WorldConfig c;
  Error err;
  EXPECT_TRUE(parse_world(head + "[line]\nsegments = 10000\n", "w.toml", c, err)) << err.to_string();
  EXPECT_TRUE(parse_world(head + "[line]\nsegments = 10\n", "w.toml", c, err)) << err.to_string();
}

TEST(WorldFile, DeeplyNestedKeysAreRefusedBeforeParsing) {
  // toml++ recurses once a level: 300,000 levels overflowed its stack.
  std::string deep = "format = \"korevo-world 2\"\n";
  for (int k = 0; k < 300000; ++k) deep += "a.";
  deep += "a = 1\n";
  EXPECT_NE(refusal(deep).find(": keys nested deeper than 32 levels"), std::string::npos);
  std::string header = "format = \"korevo-world 2\"\n[";
  for (int k = 0; k < 20000; ++k) header += "a.";
  EXPECT_NE(refusal(header + "a]\n").find("nested deeper"), std::string::npos);
  // Dots in strings and comments are not keys.
  WorldConfig c;
  Error err;
  EXPECT_TRUE(parse_world("format = \"korevo-world 2\" # " + std::string(100, '.') + "\n", "w.toml", c, err))
      << err.to_string();
  EXPECT_NE(refusal(std::string(2u << 20, ' ')).find("larger than 1 MiB"), std::string::npos);
}

TEST(Scenario, PaperLinesBeginAtTheRobotAndStayOnTheFloor) {
  const WorldConfig c;
  for (int k = 0; k < 40; ++k) {
    const Scenario sn = make_scenario(5, k, c);
    const Vec2 first = sn.world.polyline.front();
    EXPECT_LE((first - Vec2(sn.start.x, sn.start.y)).norm(), c.line_start_offset_m + 1e-9) << k;
    const Vec2 ahead = sn.world.polyline[40] - first;  // 5 segments in: the line's first direction
    const double against = std::remainder(std::atan2(ahead.y(), ahead.x()) - sn.start.heading, 2 * M_PI);
    EXPECT_LT(std::abs(against), 60 * M_PI / 180) << k;  // 10 degrees sd
    for (const Vec2& p : sn.world.polyline) ASSERT_LT(p.cwiseAbs().maxCoeff(), c.floor_size_m / 2) << k;
  }
}

// [line.paper] back_control_points: the line runs through the start, the
// robot on it away from both ends, facing either way on even odds.
TEST(Scenario, LinesThroughTheStartPassUnderTheRobotFacingEitherWay) {
  WorldConfig c;
  c.line_walk_control_points = 7;
  c.line_walk_back_control_points = 3;
  int facing_back = 0;
  for (int k = 0; k < 40; ++k) {
    const Scenario sn = make_scenario(5, k, c);
    const LineDistance d = sn.index.nearest_exhaustive(sn.start.x, sn.start.y);
    EXPECT_LT(d.distance, 0.15) << k;  // a cubic NURBS passes near its control points, not through them
    EXPECT_GT(d.segment, 10) << k;     // not at an end
    EXPECT_LT(d.segment, 190) << k;
    facing_back += std::cos(sn.start.heading) * d.tangent_x + std::sin(sn.start.heading) * d.tangent_y < 0;
    for (const Vec2& p : sn.world.polyline) ASSERT_LT(p.cwiseAbs().maxCoeff(), c.floor_size_m / 2) << k;
  }
  EXPECT_GE(facing_back, 10);
  EXPECT_LE(facing_back, 30);
}

TEST(Scenario, SearchLinesLieOnARingAwayFromTheStart) {
  WorldConfig c;
  c.scenario = ScenarioKind::Search;
  int near_start = 0;
  for (int k = 0; k < 40; ++k) {
    const Scenario sn = make_scenario(5, k, c);
    double nearest = 1e9;
    for (const Vec2& p : sn.world.polyline) nearest = std::min(nearest, (p - Vec2(sn.start.x, sn.start.y)).norm());
    near_start += nearest < 0.1;
  }
  EXPECT_LE(near_start, 2);
}

TEST(Scenario, DomainsNeverShareASeed) {
  for (std::uint64_t s = 0; s < 1000; ++s) {
    const std::uint64_t t = domain_seed(LineDomain::Training, s), v = domain_seed(LineDomain::Validation, s),
                        a = domain_seed(LineDomain::Assessment, s);
    ASSERT_EQ(seed_domain(t), LineDomain::Training);
    ASSERT_EQ(seed_domain(v), LineDomain::Validation);
    ASSERT_EQ(seed_domain(a), LineDomain::Assessment);
  }
  EXPECT_NE(domain_seed(LineDomain::Assessment, 1), domain_seed(LineDomain::Assessment, 2));
}

TEST(Stage, ViewsFollowTheWorld) {
  WorldConfig c;
  c.fog_end_m = 4.0;
  c.background_gray_medium = 100;
  EXPECT_EQ(stage_view(c, Stage::Gray).background_gray, 100);
  EXPECT_FALSE(stage_view(c, Stage::Gray).fog);
  EXPECT_EQ(stage_view(c, Stage::Black).background_gray, c.background_gray_black);
  EXPECT_TRUE(stage_view(c, Stage::BlackFog).fog);
  EXPECT_EQ(stage_view(c, Stage::BlackFog).fog_end_m, 4.0);
  EXPECT_STREQ(stage_name(Stage::BlackFog), "black+fog");
}

}  // namespace
}  // namespace korevo::desktop
