// The robot description and cost profiles: the shipped files load; unknown,
// missing and ill-typed keys are refused with the file, line and key named.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "korevo/config/config.hpp"
#include "korevo/config/toml_table.hpp"
#include "korevo/core/program.hpp"

namespace korevo::config {
namespace {

const std::string kRoot = KOREVO_SOURCE_DIR;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Config, NonAsciiOutsideStringsAndCommentsIsRefusedBeforeTomlSeesIt) {
  auto refusal = [](const std::string& text) {
    Error err;
    return config::check_toml_limits(text, "c.toml", err) ? std::string() : err.to_string();
  };
  // What the fuzz target found: toml++ 3.3 reaches __builtin_unreachable on these.
  EXPECT_EQ(refusal("a = 1\nb = 2875(\xc8\xb8\n"), "c.toml:2:10: a non-ASCII character outside a string or comment");
  EXPECT_NE(refusal("x = 0.bbbD'_\"DD\xc5\xbb"
                    "DD\n"),
            "");  // a quote inside a bare token opens no string
  EXPECT_NE(refusal("k\xc3\xa9 = 1\n"), "");
  // Inside strings of every kind, and in comments, it is TOML's and ours.
  for (const char* ok : {"a = \"caf\xc3\xa9\"\n", "a = 'caf\xc3\xa9'\n", "# caf\xc3\xa9\n", "a = 1 # caf\xc3\xa9\n",
                         "a = \"\"\"\ncaf\xc3\xa9 \"\" .\n\"\"\"\n", "a = '''\ncaf\xc3\xa9\n'''\n",
                         "a = \"\\\" caf\xc3\xa9\"\n", "a = [\"caf\xc3\xa9\", 'x']\n", "\"caf\xc3\xa9\" = 1\n"})
    EXPECT_EQ(refusal(ok), "") << ok;
}

TEST(Config, TheShippedRobotAndProfileLoad) {
  RobotSetup s;
  Error err;
  ASSERT_TRUE(load_setup(kRoot + "/configs/korebot.toml", "", s, err)) << err.to_string();
  EXPECT_DOUBLE_EQ(s.robot.wheelbase_m, 0.105);
  EXPECT_EQ(s.robot.camera.width, 160);
  EXPECT_EQ(s.robot.motors.left_address, 0x0B);
  EXPECT_EQ(s.profile_info.kind, "estimated");
  EXPECT_EQ(s.profile.cpu_hz, 400'000'000);
  EXPECT_EQ(s.profile_path, kRoot + "/profiles/pxa255-estimated.toml");
  const DriveLimits lim = s.robot.drive_limits();
  EXPECT_EQ(lim.wheelbase, to_fixed(0.105));
}

TEST(Config, ProfilesRoundTripThroughTheirText) {
  RobotSetup s;
  Error err;
  ASSERT_TRUE(load_setup(kRoot + "/configs/korebot.toml", "", s, err)) << err.to_string();
  s.profile.op[3].per_pixel_q8 = 3160491;  // needs all 8 decimals: 12345.66796875
  const std::string path = write_temp("profile-copy.toml", format_profile(s.profile, s.profile_info));
  CostProfile again;
  ProfileInfo info;
  ASSERT_TRUE(load_profile(path, again, info, err)) << err.to_string();
  for (int e = 0; e < kCostEntryCount; ++e) {
    EXPECT_EQ(again.op[e].base, s.profile.op[e].base);
    EXPECT_EQ(again.op[e].per_pixel_q8, s.profile.op[e].per_pixel_q8);
  }
  EXPECT_EQ(info.description, s.profile_info.description);
}

// Profiles written before the state primitives have no READ, WRITE,
// LASTOMEGA or LASTV: they still load, the three leaves costing what a
// constant does and WRITE what a scalar ADD does (docs/cost-profile.md).
TEST(Config, ProfilesWithoutTheStateEntriesLoadWithTheStatedDefaults) {
  RobotSetup s;
  Error err;
  ASSERT_TRUE(load_setup(kRoot + "/configs/korebot.toml", "", s, err)) << err.to_string();
  const int read = cost_entry(first_signature(Op::READ)), write = cost_entry(first_signature(Op::WRITE));
  const int constant = cost_entry(first_signature(Op::Constant));
  const Type scalars[2] = {Type::Scalar, Type::Scalar};
  const int add = cost_entry(find_signature(Op::ADD, scalars, 2));
  s.profile.op[constant] = {7, 0};
  ASSERT_NE(s.profile.op[write].base, s.profile.op[add].base);
  std::string text = format_profile(s.profile, s.profile_info);
  for (const char* key : {"\"READ\"", "\"WRITE\"", "\"LASTOMEGA\"", "\"LASTV\""}) {
    const std::size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, text.find('\n', at) - at + 1);
  }
  CostProfile p;
  ProfileInfo info;
  ASSERT_TRUE(load_profile(write_temp("before-state.toml", text), p, info, err)) << err.to_string();
  EXPECT_EQ(p.op[read].base, 7);
  EXPECT_EQ(p.op[cost_entry(first_signature(Op::LASTOMEGA))].base, 7);
  EXPECT_EQ(p.op[cost_entry(first_signature(Op::LASTV))].base, 7);
  EXPECT_EQ(p.op[write].base, s.profile.op[add].base);
  EXPECT_EQ(p.op[write].per_pixel_q8, s.profile.op[add].per_pixel_q8);
}

TEST(Config, ProfilesWithoutTheWideEntriesChargeTheNarrowOnesForBoth) {
  RobotSetup s;
  Error err;
  ASSERT_TRUE(load_setup(kRoot + "/configs/korebot.toml", "", s, err)) << err.to_string();
  const int median = first_signature(Op::MEDIAN);
  std::string text = format_profile(s.profile, s.profile_info);
  for (const char* key :
       {"\"MEDIAN.5.wide\"", "\"MEDIAN.7.wide\"", "\"STDV.3.wide\"", "\"STDV.5.wide\"", "\"STDV.7.wide\""}) {
    const std::size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, text.find('\n', at) - at + 1);
  }
  CostProfile p;
  ProfileInfo info;
  ASSERT_TRUE(load_profile(write_temp("before-histogram.toml", text), p, info, err)) << err.to_string();
  for (int side : {5, 7}) {
    EXPECT_NE(s.profile.op[cost_entry(median, side, true)].base, s.profile.op[cost_entry(median, side)].base);
    EXPECT_EQ(p.op[cost_entry(median, side, true)].base, p.op[cost_entry(median, side)].base) << side;
    EXPECT_EQ(p.op[cost_entry(median, side, true)].per_pixel_q8, p.op[cost_entry(median, side)].per_pixel_q8);
  }
  const int stdv = first_signature(Op::STDV);
  for (int side : {3, 5, 7}) {
    EXPECT_NE(s.profile.op[cost_entry(stdv, side, true)].base, s.profile.op[cost_entry(stdv, side)].base);
    EXPECT_EQ(p.op[cost_entry(stdv, side, true)].base, p.op[cost_entry(stdv, side)].base) << side;
  }
  // Any other entry missing is still an error.
  const std::size_t at = text.find("\"MEDIAN.5\"");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) - at + 1);
  EXPECT_FALSE(load_profile(write_temp("no-median5.toml", text), p, info, err));
  EXPECT_NE(err.to_string().find("MEDIAN.5"), std::string::npos) << err.to_string();
}

std::string robot_text(const std::string& drive_extra, const std::string& tail = "") {
  return "format = \"korevo-robot 1\"\n[drive]\nwheelbase_m = 0.1\nmax_wheel_speed_mps = 0.3\n"
         "max_forward_speed_mps = 0.3\nmax_angular_speed_radps = 5\n" +
         drive_extra + tail;
}

void expect_refused(const std::string& text, const std::string& part) {
  const std::string path = write_temp("robot.toml", text);
  RobotDescription r;
  Error err;
  EXPECT_FALSE(load_robot(path, r, err)) << text;
  EXPECT_NE(err.to_string().find(part), std::string::npos) << err.to_string();
  EXPECT_NE(err.to_string().find(path), std::string::npos) << err.to_string();
}

TEST(Config, RefusesBadRobotDescriptions) {
  expect_refused(robot_text("wheelbase = 3\n"), "drive.wheelbase: unknown key");
  expect_refused(robot_text("", "[camera]\nfps = \"fast\"\n"), "camera.fps: expected an integer");
  expect_refused(robot_text("", "[motors]\nleft_address = 0x20\n"), "core-voltage DAC");
  expect_refused(robot_text("", "[camera]\nwidth = 641\n"), ":8:9: camera.width: must be even and in [2, ");
  expect_refused(robot_text("", "[cameras]\n"), "cameras: unknown key");
  expect_refused("format = \"korevo-robot 1\"\n", "drive: missing table");
  expect_refused("format = \"something else\"\n", "expected 'korevo-robot 1'");
  expect_refused("format = \"korevo-robot 1\"\n[drive\n", ":2:");
  expect_refused(robot_text("max_wheel_speed_mps = 0.4\n"), ":7:");  // duplicate key: a TOML error at its line
  expect_refused(robot_text("", "[camera]\ntilt_deg = 95.0\n"), ":8:12: camera.tilt_deg: must be in [0, 90)");
  expect_refused(robot_text("", "[motors]\nunits_per_mps = -1.0\n"), "motors.units_per_mps: must be in (0, 1e7]");
  // A typo must not become the largest set point the register holds.
  expect_refused(robot_text("", "[motors]\nunits_per_mps = 1e300\n"), "motors.units_per_mps: must be in (0, 1e7]");
  expect_refused(robot_text("", "[motors]\nleft_address = 0x0C\n"), "motors.right_address: the same I2C address");
  expect_refused(robot_text("", "[motors]\n\npid_kd = 70000\n"), ":9:");  // the failing key's own line
  expect_refused(robot_text("", "[motors]\nprofile_acceleration = 256\n"), "motors.profile_acceleration: must be in");
  expect_refused(robot_text("length_m = -0.1\n"), ":7:12: drive.length_m: must be in (0, 10]");
  expect_refused("format = \"korevo-robot 1\"\n[drive]\nwheelbase_m = 0.1\n", "drive.max_wheel_speed_mps: missing");
  RobotDescription r;
  Error err;
  ASSERT_TRUE(load_robot(write_temp("ok.toml", robot_text("")), r, err)) << err.to_string();
}

TEST(Config, RefusesIncompleteProfiles) {
  RobotSetup s;
  Error err;
  ASSERT_TRUE(load_setup(kRoot + "/configs/korebot.toml", "", s, err)) << err.to_string();
  std::string text = format_profile(s.profile, s.profile_info);
  const std::size_t at = text.find("\"MEDIAN.5\"");
  ASSERT_NE(at, std::string::npos);
  std::string missing = text;
  missing.erase(at, missing.find('\n', at) - at + 1);
  CostProfile p;
  ProfileInfo info;
  EXPECT_FALSE(load_profile(write_temp("p1.toml", missing), p, info, err));
  EXPECT_NE(err.to_string().find("ops.MEDIAN.5: missing"), std::string::npos) << err.to_string();
  EXPECT_FALSE(load_profile(write_temp("p2.toml", text + "\"FOO\" = { base = 1, per_pixel = 1 }\n"), p, info, err));
  EXPECT_NE(err.to_string().find("ops.FOO: unknown key"), std::string::npos) << err.to_string();
  std::string ill_typed = text;
  const std::size_t base_at = ill_typed.find("base = ", at) + 7;
  ill_typed.replace(base_at, ill_typed.find(',', base_at) - base_at, "\"many\"");
  EXPECT_FALSE(load_profile(write_temp("p4.toml", ill_typed), p, info, err));
  EXPECT_NE(err.to_string().find("ops.MEDIAN.5.base: expected a number"), std::string::npos) << err.to_string();
  std::string negative = text;
  negative.insert(negative.find("base = ", at) + 7, "-");
  EXPECT_FALSE(load_profile(write_temp("p3.toml", negative), p, info, err));
  EXPECT_NE(err.to_string().find("ops.MEDIAN.5: costs must be"), std::string::npos) << err.to_string();
}

}  // namespace
}  // namespace korevo::config
