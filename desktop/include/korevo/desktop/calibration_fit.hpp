#pragma once
// Fitting the robot's measurements into the twin's models (docs/calibration.md):
//   fit_profile: timing samples -> a measured cost profile, by least squares
//     on the samples' cost tallies (Eigen), relative errors, Huber-weighted
//     so that a sample a scheduler interrupted does not pull the fit, and
//     non-negative;
//   fit_motors: motor samples -> the motor model's gain, lag, acceleration and
//     latency, by simulating the desktop's own MotorModel against the
//     position registers (Nelder-Mead).
#include <string>
#include <vector>

#include "korevo/calibration/samples.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/cost_profile.hpp"

namespace korevo::desktop {

struct EntryFit {
  bool measured = false;  // some sample charged this entry
  double base = 0, per_pixel = 0;
  double prior_base = 0, prior_per_pixel = 0;
};

struct ProfileFit {
  CostProfile profile;        // the prior's values where nothing was measured
  std::vector<EntryFit> ops;  // one per cost entry
  EntryFit readout, loop;     // loop: base only (overhead cycles)
  bool motor_measured = false;
  double motor_us = 0, prior_motor_us = 0;
  int samples = 0, outliers = 0;                 // outliers: weight below 0.5 at the end
  int skipped = 0;                               // samples shorter than 20 clock ticks, not used
  double median_residual = 0, max_residual = 0;  // |relative|, over the timing samples
  int clamped = 0;                               // coefficients fitted negative, fixed at 0 and the rest refitted
  // False when the samples cannot tell the coefficients apart (a HIL run:
  // every frame charges the same entries). The prior is then scaled: every
  // program entry by scale_program, the read-out by scale_readout.
  bool separable = true;
  double scale_program = 1, scale_readout = 1;
};

// `prior`: the profile to compare with and to keep where nothing was
// measured (the estimated one). Leaves (IMAGE, constants, masks) keep the
// prior's cost: the calibration programs cannot separate them from ROOT.
bool fit_profile(const calibration::TimingSamples& samples, const CostProfile& prior, ProfileFit& out, Error& err);

// A Markdown comparison, entry by entry: prior and measured base and per-pixel
// cost and their cycles on a `pixels`-pixel image.
std::string profile_comparison(const ProfileFit& fit, long pixels);

struct WheelFit {
  double gain = 1;  // wheel speed / commanded speed, in steady state
  double lag_s = 0, acceleration_mps2 = 0, latency_s = 0;
  double rms_m = 0;  // position residual
};
struct MotorFit {
  WheelFit wheel[2];                                       // left, right
  double units_per_mps = 0;                                // corrected so that the mean gain becomes 1
  double lag_s = 0, acceleration_mps2 = 0, latency_s = 0;  // the wheels' mean
};

bool fit_motors(const calibration::MotorSamples& samples, double max_speed_mps, MotorFit& out, Error& err);

// The robot description's text with the fitted motor keys replaced (comments
// and everything else kept); a key the file lacks is added to [motors].
std::string with_motor_fit(const std::string& description_text, const MotorFit& fit, const std::string& source);

}  // namespace korevo::desktop
