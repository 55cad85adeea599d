// The desktop's fits on their own: a cost profile recovered from timing
// samples made from a known profile, and malformed sample files refused
// with the line. (The chain from the robot's measurements to the fits is in
// tests/robot/test_calibration.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "korevo/calibration/plan.hpp"
#include "korevo/calibration/samples.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/calibration_fit.hpp"
#include "korevo/desktop/frame_comparison.hpp"
#include "korevo/desktop/toml_patch.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo {
namespace {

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
      if ((noise >> 20) % 10 == 0) c *= 3;                                    // interrupted
      s.reps = 10;
      s.total_ns = static_cast<std::int64_t>(c * 10 * 1e9 / truth.cpu_hz);
      samples.samples.push_back(s);
    }
  };
  const int sizes[3][2] = {{160, 120}, {80, 60}, {40, 30}};
  for (const calibration::CostPlan& plan : calibration::cost_plans())
    for (const std::string& text : {plan.with, plan.without}) {
      if (text.empty()) continue;
      Error le;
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
  Error err;
  ASSERT_TRUE(calibration::parse_timing_samples(calibration::format_timing_samples(samples), read, err))
      << err.to_string();
  CostProfile prior{};  // all zero: nothing to lean on
  desktop::ProfileFit fit;
  ASSERT_TRUE(desktop::fit_profile(read, prior, fit, err)) << err.to_string();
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
  Error le;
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
    r.total_ns =
        static_cast<std::int64_t>(static_cast<double>(prior.frame_readout.cycles(19200)) * 0.5 * 1e9 / prior.cpu_hz);
    samples.samples.push_back(r);
  }
  calibration::TimingSample tiny{calibration::SampleKind::Program, 160, 120, 1, 15'000, {}, "under 20 ticks"};
  samples.samples.push_back(tiny);
  desktop::ProfileFit fit;
  Error err;
  ASSERT_TRUE(desktop::fit_profile(samples, prior, fit, err)) << err.to_string();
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
  Error err;
  EXPECT_FALSE(calibration::parse_timing_samples("korevo-timing-samples 2\n", s, err));
  EXPECT_EQ(err.line, 1) << err.to_string();
  const std::string head = "korevo-timing-samples 1\ncpu_hz\t400000000\nclock_resolution_ns\t1\n";
  EXPECT_FALSE(calibration::parse_timing_samples(head + "sample\tprogram\t1\t1\t0\t5\t-\tx\n", s, err));
  EXPECT_NE(err.to_string().find("4: sample: REPS"), std::string::npos) << err.to_string();
  EXPECT_FALSE(calibration::parse_timing_samples(head + "sample\tprogram\t1\t1\t1\t5\tFOO.X:1:0\tx\n", s, err));
  EXPECT_NE(err.to_string().find("no cost entry 'FOO.X'"), std::string::npos) << err.to_string();
  EXPECT_FALSE(calibration::parse_timing_samples(head + "sample\tprogram\t1\t1\n", s, err));
  EXPECT_NE(err.to_string().find("expected 8"), std::string::npos) << err.to_string();
  EXPECT_FALSE(calibration::parse_timing_samples("korevo-timing-samples 1\ncpu_hz\t400000000\n", s, err));
  EXPECT_NE(err.to_string().find("missing"), std::string::npos) << err.to_string();
  calibration::MotorSamples m;
  EXPECT_FALSE(
      calibration::parse_motor_samples("korevo-motor-samples 1\nunits_per_mps\t1\ncounts_per_m\t1\n"
                                       "step\t5\t0\t0\t0\t0\nstep\t5\t0\t0\t0\t0\n",
                                       m, err));
  EXPECT_NE(err.to_string().find("5: step: times must increase"), std::string::npos) << err.to_string();
  EXPECT_FALSE(
      calibration::parse_motor_samples("korevo-motor-samples 1\nunits_per_mps\t1\ncounts_per_m\t1\n"
                                       "step\t5\t0\t0\t0\t0\nstep\t2000006\t0\t0\t0\t0\n",
                                       m, err));
  EXPECT_NE(err.to_string().find("5: step: more than 1 s after"), std::string::npos) << err.to_string();
}

// compare-frames' suggestions written into a world file: the fitted keys
// change, every other setting stays, and a file without a table gets it.
TEST(WorldFit, TheSuggestionsReplaceTheirKeysAndTheFileStillLoads) {
  desktop::WorldConfig before;
  before.scenario = desktop::ScenarioKind::Search;
  before.fog_end_m = 3.0;
  desktop::FrameComparison fit;
  fit.floor_gray = 190, fit.spot_gray_min = 140, fit.spot_gray_max = 170, fit.line_gray = 35;
  fit.camera_noise_sd = 3.25;
  const std::string text = desktop::with_frame_fit(desktop::format_world(before), fit, "frames/");
  desktop::WorldConfig after;
  Error err;
  ASSERT_TRUE(desktop::parse_world(text, "fitted.toml", after, err)) << err.to_string() << "\n" << text;
  EXPECT_EQ(after.floor_gray, 190);
  EXPECT_EQ(after.spot_gray_min, 140);
  EXPECT_EQ(after.spot_gray_max, 170);
  EXPECT_EQ(after.line_gray, 35);
  EXPECT_DOUBLE_EQ(after.camera_noise_sd, 3.2);  // written with one decimal (%.1f of 3.25)
  // Everything else as it was: with the fitted keys put back, the same world.
  after.floor_gray = before.floor_gray, after.spot_gray_min = before.spot_gray_min;
  after.spot_gray_max = before.spot_gray_max, after.line_gray = before.line_gray;
  after.camera_noise_sd = before.camera_noise_sd;
  EXPECT_EQ(desktop::world_hash(after), desktop::world_hash(before));
  // A table the file lacks is added; a root key is set before the first table.
  const std::string added = desktop::with_toml_values(
      "format = \"x\"\n[floor]\ngray = 1\n", {{"", "scenario", "\"paper\""}, {"camera", "noise_sd", "2.0"}}, "n");
  EXPECT_EQ(added, "format = \"x\"\nscenario = \"paper\"  # n\n[floor]\ngray = 1\n\n[camera]\nnoise_sd = 2.0  # n\n");
}

}  // namespace
}  // namespace korevo
