#include "korevo/config/config.hpp"

#include "korevo/core/limits.hpp"
#include "korevo/core/program.hpp"

#include <cmath>
#include <fstream>
#include <cstdio>
#include <set>
#include <sstream>

#include "korevo/config/toml_table.hpp"

namespace korevo::config {
namespace {}  // namespace

Fixed to_fixed(double v) {
  const double r = std::round(v * kOne);  // ties away from zero, as everywhere else
  if (r >= static_cast<double>(kFixedMax)) return kFixedMax;
  if (r <= static_cast<double>(kFixedMin)) return kFixedMin;
  return static_cast<Fixed>(r);
}

DriveLimits RobotDescription::drive_limits() const {
  return {to_fixed(wheelbase_m), to_fixed(max_forward_speed_mps), to_fixed(max_angular_speed_radps),
          to_fixed(max_wheel_speed_mps)};
}

bool parse_robot(const std::string& text, const std::string& path, RobotDescription& r, Error& err) {
  toml::table root;
  if (!parse_text(text, path, root, err)) return false;
  Table t(path, root, "", err);
  if (!check_format(t, "korevo-robot 1")) return false;
  t.get("name", r.name);
  t.get("profile", r.profile);
  if (const toml::table* d = t.sub("drive", true)) {
    Table s(path, *d, "drive", err);
    s.get("wheelbase_m", r.wheelbase_m, true);
    s.get("length_m", r.length_m);
    s.get("width_m", r.width_m);
    s.get("max_wheel_speed_mps", r.max_wheel_speed_mps, true);
    s.get("max_forward_speed_mps", r.max_forward_speed_mps, true);
    s.get("max_angular_speed_radps", r.max_angular_speed_radps, true);
    s.check("wheelbase_m", r.wheelbase_m > 0 && r.wheelbase_m <= 10, "must be in (0, 10]");
    s.check("length_m", r.length_m > 0 && r.length_m <= 10, "must be in (0, 10]");
    s.check("width_m", r.width_m > 0 && r.width_m <= 10, "must be in (0, 10]");
    s.check("max_wheel_speed_mps", r.max_wheel_speed_mps > 0 && r.max_wheel_speed_mps <= 100, "must be in (0, 100]");
    s.check("max_forward_speed_mps", r.max_forward_speed_mps > 0 && r.max_forward_speed_mps <= 100,
            "must be in (0, 100]");
    s.check("max_angular_speed_radps", r.max_angular_speed_radps > 0 && r.max_angular_speed_radps <= 1000,
            "must be in (0, 1000]");
    s.finish();
    if (!s.ok()) return false;
  }
  if (!t.ok()) return false;
  if (const toml::table* c = t.sub("camera", false)) {
    Table s(path, *c, "camera", err);
    CameraDescription& cam = r.camera;
    s.get("device", cam.device);
    s.get("width", cam.width);
    s.get("height", cam.height);
    s.get("fps", cam.fps);
    s.get("height_m", cam.height_m);
    s.get("tilt_deg", cam.tilt_deg);
    s.get("hfov_deg", cam.hfov_deg);
    s.get("latency_ms", cam.latency_ms);
    s.get("exposure", cam.exposure);
    s.get("gain", cam.gain);
    s.get("white_balance", cam.white_balance);
    s.check("width", cam.width >= 2 && cam.width % 2 == 0 && cam.width <= kMaxWidth,
            "must be even and in [2, " + std::to_string(kMaxWidth) + "] (the interpreter's limit)");
    s.check("height", cam.height >= 2 && cam.height % 2 == 0 && cam.height <= kMaxHeight,
            "must be even and in [2, " + std::to_string(kMaxHeight) + "] (the interpreter's limit)");
    s.check("fps", cam.fps >= 1 && cam.fps <= 120, "must be in [1, 120]");
    s.check("height_m", cam.height_m > 0 && cam.height_m <= 10, "must be in (0, 10]");
    s.check("tilt_deg", cam.tilt_deg >= 0 && cam.tilt_deg < 90, "must be in [0, 90)");
    s.check("hfov_deg", cam.hfov_deg > 0 && cam.hfov_deg < 180, "must be in (0, 180)");
    s.check("latency_ms", cam.latency_ms >= 0 && cam.latency_ms * cam.fps <= 10'000,
            "must be in [0, 10 frame periods]");
    s.finish();
    if (!s.ok()) return false;
  }
  if (!t.ok()) return false;
  if (const toml::table* m = t.sub("motors", false)) {
    Table s(path, *m, "motors", err);
    MotorDescription& mot = r.motors;
    s.get("i2c_device", mot.i2c_device);
    s.get("left_address", mot.left_address);
    s.get("right_address", mot.right_address);
    s.get("invert_left", mot.invert_left);
    s.get("invert_right", mot.invert_right);
    s.get("units_per_mps", mot.units_per_mps);
    s.get("counts_per_m", mot.counts_per_m);
    s.get("lag_s", mot.lag_s);
    s.get("acceleration_mps2", mot.acceleration_mps2);
    s.get("command_latency_ms", mot.command_latency_ms);
    s.get("pid_kp", mot.pid_kp);
    s.get("pid_kd", mot.pid_kd);
    s.get("pid_ki", mot.pid_ki);
    s.get("sample_time", mot.sample_time);
    s.get("current_limit", mot.current_limit);
    s.get("profile_max_speed", mot.profile_max_speed);
    s.get("profile_acceleration", mot.profile_acceleration);
    // Each value bounded by what the KoreMotor and the robot can do: a typo
    // (units_per_mps = 1e300) must not become the largest set point.
    s.check("units_per_mps", mot.units_per_mps > 0 && mot.units_per_mps <= 1e7, "must be in (0, 1e7]");
    s.check("counts_per_m", mot.counts_per_m > 0 && mot.counts_per_m <= 1e8, "must be in (0, 1e8]");
    s.check("lag_s", mot.lag_s >= 0 && mot.lag_s <= 2, "must be in [0, 2]");
    s.check("acceleration_mps2", mot.acceleration_mps2 > 0 && mot.acceleration_mps2 <= 100, "must be in (0, 100]");
    s.check("command_latency_ms", mot.command_latency_ms >= 0 && mot.command_latency_ms <= 1000,
            "must be in [0, 1000]");
    for (const auto& [key, value] : {std::pair{"pid_kp", mot.pid_kp}, {"pid_kd", mot.pid_kd}, {"pid_ki", mot.pid_ki}})
      s.check(key, value >= 0 && value <= 65535, "must be in [0, 65535] (a 16-bit register)");
    s.check("sample_time", mot.sample_time > 0 && mot.sample_time <= 65535,
            "must be in [1, 65535] (a 16-bit register)");
    s.check("current_limit", mot.current_limit > 0 && mot.current_limit <= 65535, "must be in [1, 65535]");
    s.check("profile_max_speed", mot.profile_max_speed > 0 && mot.profile_max_speed <= 255,
            "must be in [1, 255] (an 8-bit register)");
    s.check("profile_acceleration", mot.profile_acceleration > 0 && mot.profile_acceleration <= 255,
            "must be in [1, 255] (an 8-bit register)");
    for (const char* key : {"left_address", "right_address"}) {
      const int a = std::string(key) == "left_address" ? mot.left_address : mot.right_address;
      s.check(key, a >= 0x03 && a <= 0x77 && a != 0x20,
              std::to_string(a) + " is not a 7-bit device address (0x20 is the PXA255's core-voltage DAC)");
    }
    s.check("right_address", mot.right_address != mot.left_address, "the same I2C address as left_address");
    s.finish();
    if (!s.ok()) return false;
  }
  t.finish();
  return t.ok();
}

bool load_robot(const std::string& path, RobotDescription& r, Error& err) {
  std::string text;
  return read_config_text(path, text, err) && parse_robot(text, path, r, err);
}

std::string resolve_path(const std::string& from_file, const std::string& name) {
  if (name.empty() || name[0] == '/') return name;
  // Relative names are resolved against the folder above configs/ (the
  // project's root) when the file lives in a configs/ folder, else against
  // the file's own folder.
  std::string dir = from_file.substr(0, from_file.find_last_of('/') + 1);
  if (dir == "configs/" || (dir.size() > 8 && dir.compare(dir.size() - 9, 9, "/configs/") == 0))
    dir.resize(dir.size() - 8);
  return dir + name;
}

std::string profile_path(const std::string& robot_path, const RobotDescription& robot) {
  return resolve_path(robot_path, robot.profile);
}

namespace {
constexpr Type kScalarPair[2] = {Type::Scalar, Type::Scalar};
bool is_state_entry(int e) {
  for (Op op : {Op::READ, Op::WRITE, Op::LASTOMEGA, Op::LASTV})
    if (e == cost_entry(first_signature(op))) return true;
  return false;
}
// The entries for wide inputs (cost_profile.hpp: MEDIAN 5 and 7, STDV) and
// the narrow entry of the same side.
bool is_wide_entry(int e) {
  for (Op op : {Op::MEDIAN, Op::STDV})
    for (int side : {3, 5, 7})
      if (has_wide_entry(op, side) && e == cost_entry(first_signature(op), side, true)) return true;
  return false;
}
int narrow_entry(int wide) {
  for (Op op : {Op::MEDIAN, Op::STDV})
    for (int side : {3, 5, 7})
      if (has_wide_entry(op, side) && wide == cost_entry(first_signature(op), side, true))
        return cost_entry(first_signature(op), side);
  return wide;
}
}  // namespace

bool parse_profile(const std::string& text, const std::string& path, CostProfile& p, ProfileInfo& info, Error& err) {
  toml::table root;
  if (!parse_text(text, path, root, err)) return false;
  Table t(path, root, "", err);
  if (!check_format(t, "korevo-cost-profile 1")) return false;
  t.get("kind", info.kind, true);
  t.get("description", info.description);
  t.get("cpu_hz", p.cpu_hz, true);
  t.check("kind", info.kind == "estimated" || info.kind == "measured", "must be \"estimated\" or \"measured\"");
  t.check("cpu_hz", p.cpu_hz >= 1'000'000, "must be at least 1000000");
  if (!t.ok()) return false;

  auto term = [&](Table& tab, const char* key, CostTerm& out, bool required = true) {
    const toml::table* e = tab.sub(key, required);
    if (!e) return;
    Table s(path, *e, tab.name(key), err);
    double base = 0, per_pixel = 0;
    s.get("base", base, true);
    s.get("per_pixel", per_pixel, true);
    s.finish();
    tab.absorb(s);
    if (!s.ok()) return;
    if (base < 0 || per_pixel < 0 || base > 1e9 || per_pixel > 1e6)
      tab.fail(e->source(), tab.name(key) + ": costs must be in [0, 1e9] cycles (per pixel [0, 1e6])");
    out.base = static_cast<std::int32_t>(std::lround(base));
    out.per_pixel_q8 = static_cast<std::int32_t>(std::lround(per_pixel * 256));
  };

  if (const toml::table* l = t.sub("loop", true)) {
    Table s(path, *l, "loop", err);
    term(s, "frame_readout", p.frame_readout);
    s.get("overhead_cycles", p.loop_overhead_cycles, true);
    s.get("motor_command_us", p.motor_command_us, true);
    s.check("overhead_cycles", p.loop_overhead_cycles >= 0, "must not be negative");
    s.check("motor_command_us", p.motor_command_us >= 0, "must not be negative");
    s.finish();
    if (!s.ok()) return false;
  }
  if (!t.ok()) return false;
  if (const toml::table* o = t.sub("ops", true)) {
    Table s(path, *o, "ops", err);
    for (int e = 0; e < kCostEntryCount; ++e) {
      char name[24];
      cost_entry_name(e, name);
      term(s, name, p.op[e], !is_state_entry(e) && !is_wide_entry(e));
      if (!s.ok()) return false;
    }
    // Profiles from before the state primitives: READ, LASTOMEGA and LASTV,
    // leaves, cost what a constant does; WRITE what a scalar ADD does (a call,
    // a load and a store).
    const int write = cost_entry(first_signature(Op::WRITE));
    for (Op leaf : {Op::READ, Op::LASTOMEGA, Op::LASTV})
      if (!o->contains(op_name(leaf)))
        p.op[cost_entry(first_signature(leaf))] = p.op[cost_entry(first_signature(Op::Constant))];
    if (!o->contains("WRITE")) p.op[write] = p.op[cost_entry(find_signature(Op::ADD, kScalarPair, 2))];
    // Profiles from before the wide entries: each costs what its narrow
    // entry says. For MEDIAN that is the network such profiles measured,
    // which the robot still runs on wide inputs (narrow ones are overcharged
    // until re-measured); for STDV the narrow kernel (wide inputs are
    // undercharged).
    for (int e = 0; e < kCostEntryCount; ++e) {
      if (!is_wide_entry(e)) continue;
      char name[24];
      cost_entry_name(e, name);
      if (!o->contains(name)) p.op[e] = p.op[narrow_entry(e)];
    }
    s.finish();
    if (!s.ok()) return false;
  }
  t.finish();
  return t.ok();
}

bool load_profile(const std::string& path, CostProfile& p, ProfileInfo& info, Error& err) {
  std::string text;
  return read_config_text(path, text, err) && parse_profile(text, path, p, info, err);
}

std::string format_profile(const CostProfile& p, const ProfileInfo& info) {
  std::ostringstream o;
  // q8 / 256 has at most 8 decimals: print them all (trailing zeros cut), so
  // that the value reads back exactly.
  auto exact_q8 = [](std::int32_t q8) {
    char b[32];
    std::snprintf(b, sizeof b, "%.8f", q8 / 256.0);
    std::string t = b;
    while (t.back() == '0') t.pop_back();
    if (t.back() == '.') t.pop_back();
    return t;
  };
  auto term = [&](const CostTerm& t) {
    return "{ base = " + std::to_string(t.base) + ", per_pixel = " + exact_q8(t.per_pixel_q8) + " }";
  };
  o << "# korevo cost profile: XScale cycles per primitive (docs/cost-profile.md)\n";
  o << "format = \"korevo-cost-profile 1\"\n";
  o << "kind = \"" << info.kind << "\"\n";
  o << "description = " << toml::value<std::string>(info.description) << "\n";
  o << "cpu_hz = " << p.cpu_hz << "\n\n[loop]\n";
  o << "frame_readout = " << term(p.frame_readout) << "\n";
  o << "overhead_cycles = " << p.loop_overhead_cycles << "\n";
  o << "motor_command_us = " << p.motor_command_us << "\n\n[ops]\n";
  for (int e = 0; e < kCostEntryCount; ++e) {
    char name[24];
    cost_entry_name(e, name);
    o << "\"" << name << "\" = " << term(p.op[e]) << "\n";
  }
  return o.str();
}

}  // namespace korevo::config

namespace korevo::config {

bool load_setup(const std::string& robot_path, const std::string& profile_override, RobotSetup& out, Error& err) {
  if (!load_robot(robot_path, out.robot, err)) return false;
  out.robot_path = robot_path;
  out.profile_path = profile_override.empty() ? profile_path(robot_path, out.robot) : profile_override;
  return load_profile(out.profile_path, out.profile, out.profile_info, err);
}

}  // namespace korevo::config
