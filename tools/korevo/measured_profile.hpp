#pragma once
// A measured profile from timing samples, shared by fit-profile and hil --fit-profile.
#include <string>

#include "korevo/calibration/samples.hpp"
#include "korevo/core/error.hpp"
#include "korevo/desktop/calibration_fit.hpp"

namespace korevo::cli {

// Fits `samples` against the profile at `prior_path` (read into `prior`);
// throws CommandError on failure.
desktop::ProfileFit fit_profile_or_throw(const calibration::TimingSamples& samples, const std::string& prior_path,
                                         CostProfile& prior);
// The profile file's text: kind "measured", a description of the fit, and
// the comparison with the prior as comments.
std::string measured_profile_text(const desktop::ProfileFit& fit, const std::string& source, const std::string& machine,
                                  long pixels);
// One line: samples, residuals, outliers, and whether the prior was scaled.
std::string fit_summary(const desktop::ProfileFit& fit);
// For write_checked_or_throw: does `file` load as a cost profile?
bool loads_as_profile(const std::string& file, Error& why);

}  // namespace korevo::cli
