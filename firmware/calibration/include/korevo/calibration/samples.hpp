#pragma once
// The raw measurements calibration takes on the robot, as text files the
// desktop fits (docs/calibration.md has the formats):
//
//   timing samples (korevo-robot calibrate):  "korevo-timing-samples 1"
//     each sample: what ran, how often, the total time, and what the cost
//     profile charges for one run of it (a CostTally, plus the frame
//     read-out and the controller loop), so a fit needs no program parser;
//   motor samples (korevo-robot calibrate --motors): "korevo-motor-samples 1"
//     the set points commanded and the position registers read, over time.
//
// Readers are strict: a bad line is refused with its number. Standard
// library only: the robot writes these files.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "korevo/core/error.hpp"
#include "korevo/core/cost_profile.hpp"

namespace korevo::calibration {

enum class SampleKind : std::uint8_t {
  Program,  // `reps` evaluations of a program (label: its expression)
  Readout,  // `reps` frame read-outs (set_image)
  Loop,     // `reps` whole controller steps on an in-memory camera and idle motors
  Motor,    // `reps` set-point writes of both motors over I2C
};
const char* kind_name(SampleKind k);

// What the profile charges for one repetition.
struct SampleCounts {
  CostTally ops;
  std::int64_t readout_calls = 0, readout_pixels = 0;
  std::int64_t loop_calls = 0;
};

struct TimingSample {
  SampleKind kind = SampleKind::Program;
  int width = 0, height = 0;  // the image
  std::int64_t reps = 0;      // repetitions timed together
  std::int64_t total_ns = 0;  // their time
  SampleCounts counts;        // of one repetition
  std::string label;
};

struct TimingSamples {
  std::int32_t cpu_hz = 400'000'000;
  std::int64_t clock_resolution_ns = 0;
  std::vector<std::pair<std::string, std::string>> meta;  // machine, kernel, ... (informative)
  std::vector<TimingSample> samples;
};

std::string format_timing_samples(const TimingSamples& s);
// `err` is "LINE: problem".
bool parse_timing_samples(std::string_view text, TimingSamples& out, Error& err);

struct MotorSample {
  std::int64_t t_us = 0;                           // since the first sample
  std::int32_t left_q16 = 0, right_q16 = 0;        // the wheel set points in force (m/s, Q16.16)
  std::int32_t left_counts = 0, right_counts = 0;  // position registers (sign as the wheels drive)
};

struct MotorSamples {
  double units_per_mps = 0;  // of the description the set points were converted with
  double counts_per_m = 0;
  std::vector<std::pair<std::string, std::string>> meta;
  std::vector<MotorSample> samples;
};

std::string format_motor_samples(const MotorSamples& s);
bool parse_motor_samples(std::string_view text, MotorSamples& out, Error& err);

}  // namespace korevo::calibration
