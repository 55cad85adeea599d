// Calibration end to end in one process: the robot's measurements (timing on
// this machine; speed steps on emulated KoreMotors with known dynamics) and
// the desktop's fits, which must recover what the emulation was given.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../support/emulated_kernel.hpp"
#include "calibration.hpp"
#include "korevo/calibration/plan.hpp"
#include "korevo/calibration/samples.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/calibration_fit.hpp"
#include "robot_run.hpp"

namespace korevo {
namespace {

config::RobotDescription description() {
  config::RobotDescription d;
  Error err;
  EXPECT_TRUE(config::load_robot(std::string(KOREVO_SOURCE_DIR "/configs/korebot.toml"), d, err)) << err.to_string();
  return d;
}

TEST(MotorCalibration, TheFitRecoversTheEmulatedMotorsParameters) {
  test::EmulatedKernel k;
  // The true motors: 8 speed units per count a second (the description
  // assumes 7.2: the wheels run at 90% of the command), a 80 ms lag and a
  // 0.8 m/s^2 acceleration limit.
  const config::RobotDescription d = description();
  const double true_units_per_mps = 8.0 * d.motors.counts_per_m;
  for (auto& [a, m] : k.motors) {
    m.units_per_count_s = 8.0;
    m.lag_s = 0.08;
    m.accel_units_s2 = 0.8 * true_units_per_mps;
  }
  hal::KoreMotors motors(k, robot::motor_settings(d));
  ASSERT_TRUE(motors.open()) << motors.error().to_string();
  calibration::MotorSamples samples;
  Error err;
  ASSERT_TRUE(robot::calibrate_motors(k, motors, d, robot::MotorCalibrationOptions{}, samples, err)) << err.to_string();
  EXPECT_EQ(test::EmulatedKernel::set_point(k.motors[0x0B]), 0) << "the motors are stopped at the end";
  EXPECT_GT(samples.samples.size(), 2500u);  // 15 s every 5 ms

  // Through the file format, as the desktop would read it.
  calibration::MotorSamples read;
  ASSERT_TRUE(calibration::parse_motor_samples(calibration::format_motor_samples(samples), read, err))
      << err.to_string();
  desktop::MotorFit fit;
  ASSERT_TRUE(desktop::fit_motors(read, d.max_wheel_speed_mps, fit, err)) << err.to_string();
  for (const desktop::WheelFit& w : fit.wheel) {
    EXPECT_NEAR(w.gain, 0.9, 0.01);
    EXPECT_NEAR(w.lag_s, 0.08, 0.08 * 0.15);
    EXPECT_NEAR(w.acceleration_mps2, 0.8, 0.8 * 0.15);
    // The true latency is a few I2C transfers (under 1 ms); the position
    // error hardly tells a few ms of latency from a shorter lag and a
    // steeper ramp, so only their sum is sharp.
    EXPECT_LT(w.latency_s, 0.01);
    EXPECT_NEAR(w.lag_s + w.latency_s, 0.08, 0.08 * 0.1);
    EXPECT_LT(w.rms_m, 0.002);
  }
  EXPECT_NEAR(fit.units_per_mps, true_units_per_mps, true_units_per_mps * 0.01);
}

TEST(MotorCalibration, TheFittedKeysReplaceTheirLinesAndNothingElse) {
  desktop::MotorFit fit;
  fit.units_per_mps = 160000, fit.lag_s = 0.08, fit.acceleration_mps2 = 0.8, fit.latency_s = 0.001;
  const std::string in =
      "name = \"k\"\nlist = [\n  [1, 2],\n]\n[ motors ]\nlag_s = 0.05   # assumed\npid_kp = 9\n"
      "[camera]\nlag_s = 3\n";
  const std::string text = desktop::with_motor_fit(in, fit, "s.txt");
  EXPECT_NE(text.find("pid_kp = 9"), std::string::npos);
  EXPECT_NE(text.find("lag_s = 0.0800  # fitted by korevo fit-motors from s.txt; was: 0.05 # assumed"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("[camera]\nlag_s = 3\n"), std::string::npos) << "other sections are left alone";
  EXPECT_NE(text.find("  [1, 2],\n]\n"), std::string::npos) << "an array's line is not a header";
  // The keys the file lacks go into its [motors], before the next table.
  const std::size_t motors = text.find("[ motors ]"), camera = text.find("[camera]");
  const std::size_t units = text.find("units_per_mps = 160000.0");
  EXPECT_TRUE(units > motors && units < camera) << text;
  EXPECT_EQ(text.find("[motors]"), std::string::npos) << "no second motors table";
  // Without a [motors] table, one is added.
  EXPECT_NE(desktop::with_motor_fit("name = \"k\"\n", fit, "s").find("[motors]\nunits_per_mps"), std::string::npos);
}

TEST(MotorCalibration, AFaultStopsTheMotorsAndSaysWhy) {
  test::EmulatedKernel k;
  const config::RobotDescription d = description();
  hal::KoreMotors motors(k, robot::motor_settings(d));
  ASSERT_TRUE(motors.open());
  k.nacks = 1000;
  k.nack_forever = true;
  k.nack_address = 0x0C;
  calibration::MotorSamples samples;
  Error err;
  EXPECT_FALSE(robot::calibrate_motors(k, motors, d, robot::MotorCalibrationOptions{}, samples, err));
  EXPECT_FALSE(err.message.empty());
  EXPECT_EQ(test::EmulatedKernel::set_point(k.motors[0x0B]), 0);
}

TEST(TimingCalibration, QuickSamplesOnThisMachineFitIntoAProfileThatLoads) {
  const config::RobotDescription d = description();
  robot::TimingOptions o;
  o.width = d.camera.width;
  o.height = d.camera.height;
  o.sample_ns = 1'000'000;
  o.samples_per_case = 2;
  CostProfile prior;
  config::ProfileInfo info;
  Error cerr;
  ASSERT_TRUE(
      config::load_profile(std::string(KOREVO_SOURCE_DIR "/profiles/pxa255-estimated.toml"), prior, info, cerr));
  calibration::TimingSamples s;
  std::FILE* log = std::tmpfile();
  ASSERT_TRUE(robot::measure_timing(prior, o, nullptr, s, log));
  std::fclose(log);
  int programs = 0, readouts = 0, loops = 0;
  for (const auto& x : s.samples) {
    programs += x.kind == calibration::SampleKind::Program;
    readouts += x.kind == calibration::SampleKind::Readout;
    loops += x.kind == calibration::SampleKind::Loop;
    EXPECT_GT(x.total_ns, 0);
  }
  EXPECT_GT(programs, 100);
  EXPECT_EQ(readouts, 6);
  EXPECT_EQ(loops, 2);
  desktop::ProfileFit fit;
  Error err;
  ASSERT_TRUE(desktop::fit_profile(s, prior, fit, err)) << err.to_string();
  for (int e = 0; e < kCostEntryCount; ++e) {
    char name[24];
    cost_entry_name(e, name);
    const std::string n = name;
    EXPECT_EQ(fit.ops[e].measured,
              n != "IMAGE" && n != "CONST" && n != "MASK" && n != "READ" && n != "LASTOMEGA" && n != "LASTV")
        << n;
  }
  EXPECT_TRUE(fit.readout.measured);
  EXPECT_TRUE(fit.loop.measured);
  EXPECT_FALSE(fit.motor_measured);
  EXPECT_EQ(fit.profile.motor_command_us, prior.motor_command_us);
  // Written and read back in the profile format.
  const std::string text = config::format_profile(fit.profile, {"measured", "test"});
  const std::string path = ::testing::TempDir() + "/measured.toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  CostProfile back;
  ASSERT_TRUE(config::load_profile(path, back, info, cerr)) << cerr.to_string();
  EXPECT_EQ(info.kind, "measured");
  EXPECT_EQ(back.op[cost_entry(0)].base, fit.profile.op[cost_entry(0)].base);
}

}  // namespace
}  // namespace korevo
