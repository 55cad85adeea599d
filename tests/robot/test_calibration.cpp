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
  config::ConfigError err;
  EXPECT_TRUE(config::load_robot(std::string(KOREVO_SOURCE_DIR) + "/configs/korebot.toml", d, err)) << err.message;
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
  ASSERT_TRUE(motors.open()) << motors.error();
  calibration::MotorSamples samples;
  std::string err;
  ASSERT_TRUE(robot::calibrate_motors(k, motors, d, robot::MotorCalibrationOptions{}, samples, err)) << err;
  EXPECT_EQ(test::EmulatedKernel::set_point(k.motors[0x0B]), 0) << "the motors are stopped at the end";
  EXPECT_GT(samples.samples.size(), 2500u);  // 15 s every 5 ms

  // Through the file format, as the desktop would read it.
  calibration::MotorSamples read;
  ASSERT_TRUE(calibration::parse_motor_samples(calibration::format_motor_samples(samples), read, err)) << err;
  desktop::MotorFit fit;
  ASSERT_TRUE(desktop::fit_motors(read, d.max_wheel_speed_mps, fit, err)) << err;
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
  EXPECT_NE(text.find("lag_s = 0.0800  # fitted by korevo fit-motors from s.txt; was:  0.05   # assumed"),
            std::string::npos) << text;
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
  std::string err;
  EXPECT_FALSE(robot::calibrate_motors(k, motors, d, robot::MotorCalibrationOptions{}, samples, err));
  EXPECT_FALSE(err.empty());
  EXPECT_EQ(test::EmulatedKernel::set_point(k.motors[0x0B]), 0);
}

// Timing samples made from a known profile: the fit must give it back, even
// with a tenth of the samples disturbed (as a scheduler would).
TEST(ProfileFit, RecoversAKnownProfileFromThePlansTalliesDespiteOutliers) {
  CostProfile truth{};
  for (int e = 0; e < kCostEntryCount; ++e) {
    char name[24];
    cost_entry_name(e, name);
    const std::string n = name;
    if (n == "IMAGE" || n == "CONST" || n == "MASK") continue;
    truth.op[e] = {300 + 97 * e, (e % 7) * 256 + 128};
  }
  truth.frame_readout = {150, 3 * 256};
  truth.loop_overhead_cycles = 12'000;
  auto interp = std::make_unique<Interpreter>(truth);
  auto program = std::make_unique<Program>();
  calibration::TimingSamples samples;
  samples.cpu_hz = truth.cpu_hz;
  std::uint32_t noise = 1;
  auto add = [&](calibration::TimingSample s, double cycles) {
    for (int k = 0; k < 5; ++k) {
      noise = noise * 1664525u + 1013904223u;
      double c = cycles * (1 + ((noise >> 8) % 1000 / 1000.0 - 0.5) * 0.02);  // +-1%
      if ((noise >> 20) % 10 == 0) c *= 3;  // interrupted
      s.reps = 10;
      s.total_ns = static_cast<std::int64_t>(c * 10 * 1e9 / truth.cpu_hz);
      samples.samples.push_back(s);
    }
  };
  const int sizes[3][2] = {{160, 120}, {80, 60}, {40, 30}};
  for (const calibration::CostPlan& plan : calibration::cost_plans())
    for (const std::string& text : {plan.with, plan.without}) {
      if (text.empty()) continue;
      LoadError le;
      ASSERT_TRUE(parse_expression(text, *program, le)) << text;
      for (const auto& sz : sizes) {
        std::vector<std::uint8_t> img(static_cast<std::size_t>(sz[0]) * sz[1], 100);
        interp->set_image(img.data(), sz[0], sz[1], sz[0]);
        calibration::TimingSample s{calibration::SampleKind::Program, sz[0], sz[1], 0, 0, {}, text};
        const EvalResult e = interp->run(*program, &s.counts.ops);
        add(s, static_cast<double>(e.cycles));
      }
    }
  for (const auto& sz : sizes) {
    calibration::TimingSample s{calibration::SampleKind::Readout, sz[0], sz[1], 0, 0, {}, "readout"};
    s.counts.readout_calls = 1;
    s.counts.readout_pixels = sz[0] * sz[1];
    add(s, static_cast<double>(truth.frame_readout.cycles(sz[0] * sz[1])));
  }
  {
    calibration::TimingSample s{calibration::SampleKind::Loop, 160, 120, 0, 0, {}, "loop"};
    s.counts.readout_calls = 1;
    s.counts.readout_pixels = 19200;
    s.counts.loop_calls = 1;
    add(s, static_cast<double>(truth.frame_readout.cycles(19200) + truth.loop_overhead_cycles));
  }
  // Through the file format.
  calibration::TimingSamples read;
  std::string err;
  ASSERT_TRUE(calibration::parse_timing_samples(calibration::format_timing_samples(samples), read, err)) << err;
  CostProfile prior{};  // all zero: nothing to lean on
  desktop::ProfileFit fit;
  ASSERT_TRUE(desktop::fit_profile(read, prior, fit, err)) << err;
  EXPECT_GT(fit.outliers, 0);
  for (int e = 0; e < kCostEntryCount; ++e) {
    if (!fit.ops[e].measured) continue;
    char name[24];
    cost_entry_name(e, name);
    // Compared at a full image, where the per-pixel part dominates.
    const double want = truth.op[e].base + truth.op[e].per_pixel_q8 / 256.0 * 19200;
    const double got = fit.profile.op[e].base + fit.profile.op[e].per_pixel_q8 / 256.0 * 19200;
    bool per_pixel = false;
    for (const auto& x : read.samples) per_pixel = per_pixel || x.counts.ops.pixels[e] > 0;
    if (!per_pixel)
      EXPECT_NEAR(fit.profile.op[e].base, truth.op[e].base, truth.op[e].base * 0.05 + 5) << name;
    else
      EXPECT_NEAR(got, want, want * 0.04) << name;  // samples carry +-1%; an entry is a difference of two
  }
  EXPECT_NEAR(fit.profile.loop_overhead_cycles, 12'000, 600);
  EXPECT_NEAR(fit.profile.frame_readout.per_pixel_q8, 3 * 256, 10);
  EXPECT_LT(fit.median_residual, 0.01);
}

// A HIL run charges the same entries on every frame: the fit cannot tell
// them apart and scales the prior instead, by what the frames measured.
TEST(ProfileFit, SamplesThatCannotSeparateTheEntriesScaleThePrior) {
  CostProfile prior{};
  for (int e = 0; e < kCostEntryCount; ++e) prior.op[e] = {1000, 2 * 256};
  prior.frame_readout = {100, 256};
  auto interp = std::make_unique<Interpreter>(prior);
  auto program = std::make_unique<Program>();
  LoadError le;
  ASSERT_TRUE(parse_expression("(ROOT (CoGH (THRESH IMAGE 100)) (MMEAN IMAGE))", *program, le));
  std::vector<std::uint8_t> img(160 * 120, 90);
  interp->set_image(img.data(), 160, 120, 160);
  calibration::TimingSamples samples;
  samples.clock_resolution_ns = 1000;
  for (int k = 0; k < 50; ++k) {
    calibration::TimingSample s{calibration::SampleKind::Program, 160, 120, 1, 0, {}, "frame"};
    const EvalResult e = interp->run(*program, &s.counts.ops);
    s.total_ns = static_cast<std::int64_t>(static_cast<double>(e.cycles) * 1.3 * 1e9 / prior.cpu_hz) + (k % 3) * 100;
    samples.samples.push_back(s);
    calibration::TimingSample r{calibration::SampleKind::Readout, 160, 120, 1, 0, {}, "frame"};
    r.counts.readout_calls = 1, r.counts.readout_pixels = 19200;
    r.total_ns = static_cast<std::int64_t>(static_cast<double>(prior.frame_readout.cycles(19200)) * 0.5 * 1e9 / prior.cpu_hz);
    samples.samples.push_back(r);
  }
  calibration::TimingSample tiny{calibration::SampleKind::Program, 160, 120, 1, 15'000, {}, "under 20 ticks"};
  samples.samples.push_back(tiny);
  desktop::ProfileFit fit;
  std::string err;
  ASSERT_TRUE(desktop::fit_profile(samples, prior, fit, err)) << err;
  EXPECT_FALSE(fit.separable);
  EXPECT_EQ(fit.skipped, 1);
  EXPECT_NEAR(fit.scale_program, 1.3, 0.01);
  EXPECT_NEAR(fit.scale_readout, 0.5, 0.01);
  const int thresh = cost_entry(first_signature(Op::THRESH));
  EXPECT_NEAR(fit.profile.op[thresh].base, 1300, 15);
  EXPECT_NEAR(fit.profile.op[thresh].per_pixel_q8, 2.6 * 256, 8);
  EXPECT_EQ(fit.profile.op[cost_entry(first_signature(Op::MEDIAN), 5)].base, 1000) << "not charged: kept";
}

TEST(TimingSamples, MalformedFilesAreRefusedWithTheLine) {
  calibration::TimingSamples s;
  std::string err;
  EXPECT_FALSE(calibration::parse_timing_samples("korevo-timing-samples 2\n", s, err));
  EXPECT_EQ(err.rfind("1: ", 0), 0u) << err;
  const std::string head = "korevo-timing-samples 1\ncpu_hz\t400000000\nclock_resolution_ns\t1\n";
  EXPECT_FALSE(calibration::parse_timing_samples(head + "sample\tprogram\t1\t1\t0\t5\t-\tx\n", s, err));
  EXPECT_NE(err.find("4: sample: REPS"), std::string::npos) << err;
  EXPECT_FALSE(calibration::parse_timing_samples(head + "sample\tprogram\t1\t1\t1\t5\tFOO.X:1:0\tx\n", s, err));
  EXPECT_NE(err.find("no cost entry 'FOO.X'"), std::string::npos) << err;
  EXPECT_FALSE(calibration::parse_timing_samples(head + "sample\tprogram\t1\t1\n", s, err));
  EXPECT_NE(err.find("expected 8"), std::string::npos) << err;
  EXPECT_FALSE(calibration::parse_timing_samples("korevo-timing-samples 1\ncpu_hz\t400000000\n", s, err));
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  calibration::MotorSamples m;
  EXPECT_FALSE(calibration::parse_motor_samples("korevo-motor-samples 1\nunits_per_mps\t1\ncounts_per_m\t1\n"
                                                "step\t5\t0\t0\t0\t0\nstep\t5\t0\t0\t0\t0\n", m, err));
  EXPECT_NE(err.find("5: step: times must increase"), std::string::npos) << err;
  EXPECT_FALSE(calibration::parse_motor_samples("korevo-motor-samples 1\nunits_per_mps\t1\ncounts_per_m\t1\n"
                                                "step\t5\t0\t0\t0\t0\nstep\t2000006\t0\t0\t0\t0\n", m, err));
  EXPECT_NE(err.find("5: step: more than 1 s after"), std::string::npos) << err;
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
  config::ConfigError cerr;
  ASSERT_TRUE(config::load_profile(std::string(KOREVO_SOURCE_DIR) + "/profiles/pxa255-estimated.toml", prior, info, cerr));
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
  std::string err;
  ASSERT_TRUE(desktop::fit_profile(s, prior, fit, err)) << err;
  for (int e = 0; e < kCostEntryCount; ++e) {
    char name[24];
    cost_entry_name(e, name);
    const std::string n = name;
    EXPECT_EQ(fit.ops[e].measured, n != "IMAGE" && n != "CONST" && n != "MASK") << n;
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
  ASSERT_TRUE(config::load_profile(path, back, info, cerr)) << cerr.message;
  EXPECT_EQ(info.kind, "measured");
  EXPECT_EQ(back.op[cost_entry(0)].base, fit.profile.op[cost_entry(0)].base);
}

}  // namespace
}  // namespace korevo
