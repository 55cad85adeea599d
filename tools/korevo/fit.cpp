// korevo fit-profile and fit-motors: the robot's calibration samples
// (korevo-robot calibrate) fitted into a measured cost profile and a robot
// description with the motors' measured parameters (docs/calibration.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/config/config.hpp"
#include "korevo/desktop/calibration_fit.hpp"
#include "measured_profile.hpp"

namespace korevo::cli {

bool loads_as_profile(const std::string& file, Error& why) {
  CostProfile check;
  config::ProfileInfo info;
  return config::load_profile(file, check, info, why);
}

std::string fit_summary(const desktop::ProfileFit& fit) {
  char s[512];
  std::snprintf(s, sizeof s,
                "%d samples (%d shorter than 20 clock ticks left out), median residual %.1f%%, largest %.1f%%, %d "
                "outliers down-weighted, %d coefficients fixed at 0",
                fit.samples, fit.skipped, 100 * fit.median_residual, 100 * fit.max_residual, fit.outliers, fit.clamped);
  std::string text = s;
  if (!fit.separable) {
    std::snprintf(s, sizeof s,
                  "; the samples cannot tell the entries apart, so the prior was scaled: its program entries by "
                  "%.3f, its read-out by %.3f",
                  fit.scale_program, fit.scale_readout);
    text += s;
  }
  return text;
}

std::string measured_profile_text(const desktop::ProfileFit& fit, const std::string& source, const std::string& machine,
                                  long pixels) {
  const std::string summary = "Measured on " + machine + " and fitted by korevo fit-profile from " + source + ": " +
                              fit_summary(fit) + "; entries not measured keep the prior's values";
  std::string text = config::format_profile(fit.profile, config::ProfileInfo{"measured", summary});
  text += "\n# Measured against the prior profile (korevo fit-profile):\n";
  std::istringstream table(desktop::profile_comparison(fit, pixels));
  for (std::string line; std::getline(table, line);) text += "# " + line + "\n";
  return text;
}

desktop::ProfileFit fit_profile_or_throw(const calibration::TimingSamples& samples, const std::string& prior_path,
                                         CostProfile& prior) {
  config::ProfileInfo info;
  Error cerr;
  if (!config::load_profile(prior_path, prior, info, cerr)) throw CommandError(cerr.to_string());
  desktop::ProfileFit fit;
  Error err;
  if (!desktop::fit_profile(samples, prior, fit, err)) throw CommandError(err.to_string());
  return fit;
}

void add_fit_profile_command(CLI::App& app) {
  struct Options {
    std::string samples, out, prior, config = config::kDefaultRobotPath;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("fit-profile",
                         "Fit a measured cost profile to timing samples of korevo-robot calibrate (robust least "
                         "squares) and compare it with the estimated one, entry by entry");
  cmd->add_option("samples", o->samples, "timing samples (korevo-robot calibrate --out)")->required();
  cmd->add_option("--out", o->out, "measured profile to write (TOML, the estimated one's format)")->required();
  cmd->add_option("--prior", o->prior,
                  "profile to compare with and keep where nothing was measured (default: the "
                  "robot description's)");
  cmd->add_option("--config", o->config, "robot description")->capture_default_str();
  cmd->callback([o] {
    calibration::TimingSamples s;
    Error err;
    if (!calibration::parse_timing_samples(read_file_or_throw(o->samples, std::size_t{64} << 20, "a samples file"), s,
                                           err))
      throw CommandError(o->samples + ":" + err.to_string());
    const config::RobotSetup setup = load_setup_or_throw(o->config, o->prior);
    CostProfile prior;
    const desktop::ProfileFit fit = fit_profile_or_throw(s, setup.profile_path, prior);
    std::string machine = "an unnamed machine";
    for (const auto& [k, v] : s.meta)
      if (k == "machine") machine = v;
    for (const auto& [k, v] : s.meta)
      if (k == "kernel") machine += " (" + v + ")";
    const long pixels = long{setup.robot.camera.width} * setup.robot.camera.height;
    write_checked_or_throw(o->out, measured_profile_text(fit, o->samples, machine, pixels), loads_as_profile);
    std::printf("%s", desktop::profile_comparison(fit, pixels).c_str());
    std::printf("fit: %s\n", fit_summary(fit).c_str());
    std::printf("wrote %s (measured; prior %s)\n", o->out.c_str(), setup.profile_path.c_str());
  });
}

void add_fit_motors_command(CLI::App& app) {
  struct Options {
    std::string samples, out, config = config::kDefaultRobotPath;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("fit-motors",
                         "Fit the motor model (gain, lag, acceleration, latency) and the speed-unit constant to motor "
                         "samples of korevo-robot calibrate --motors; write them into a robot description");
  cmd->add_option("samples", o->samples, "motor samples (korevo-robot calibrate --motors --out)")->required();
  cmd->add_option("--config", o->config, "robot description to start from")->capture_default_str();
  cmd->add_option("--out", o->out, "robot description to write (the input with the [motors] keys replaced)")
      ->required();
  cmd->callback([o] {
    calibration::MotorSamples s;
    Error err;
    if (!calibration::parse_motor_samples(read_file_or_throw(o->samples, std::size_t{64} << 20, "a samples file"), s,
                                          err))
      throw CommandError(o->samples + ":" + err.to_string());
    config::RobotDescription robot;
    Error cerr;
    if (!config::load_robot(o->config, robot, cerr)) throw CommandError(cerr.to_string());
    desktop::MotorFit fit;
    if (!desktop::fit_motors(s, robot.max_wheel_speed_mps, fit, err))
      throw CommandError(o->samples + ": " + err.to_string());
    std::printf("%-6s %8s %9s %12s %11s %9s\n", "wheel", "gain", "lag_s", "accel_mps2", "latency_ms", "rms_mm");
    const char* names[2] = {"left", "right"};
    for (int w = 0; w < 2; ++w)
      std::printf("%-6s %8.4f %9.4f %12.3f %11.2f %9.2f\n", names[w], fit.wheel[w].gain, fit.wheel[w].lag_s,
                  fit.wheel[w].acceleration_mps2, fit.wheel[w].latency_s * 1e3, fit.wheel[w].rms_m * 1e3);
    std::printf("units_per_mps %.1f (was %.1f): the set points now give the commanded speed\n", fit.units_per_mps,
                s.units_per_mps);
    if (std::abs(fit.wheel[0].gain - fit.wheel[1].gain) > 0.05 * (fit.wheel[0].gain + fit.wheel[1].gain) / 2)
      std::printf("warning: the wheels' gains differ by more than 5%%; the description has one constant for both\n");
    write_checked_or_throw(
        o->out,
        desktop::with_motor_fit(read_file_or_throw(o->config, config::kMaxConfigBytes, "a robot description"), fit,
                                o->samples),
        [](const std::string& file, Error& why) {
          config::RobotDescription check;
          return config::load_robot(file, check, why);
        });
    std::printf("wrote %s\n", o->out.c_str());
  });
}

}  // namespace korevo::cli
