#pragma once
// What calibration measures: for every cost entry, a small program that
// executes it once, the baseline program without it, and whether its cost
// grows with the image. The estimator (tools/profile) differences the two
// programs' instruction counts; the robot's calibration times the programs
// and fits all entries at once on their cost tallies (docs/calibration.md).
#include <string>
#include <vector>

namespace korevo::calibration {

struct CostPlan {
  int entry;            // cost_entry() index
  std::string with;     // a program executing the entry once
  std::string without;  // its baseline; empty for ROOT
  bool per_pixel;       // measured at several image sizes
};

// Every entry except the leaves (IMAGE, constants, masks, READ), which cost nothing
// by convention (docs/cost-profile.md), in entry order.
std::vector<CostPlan> cost_plans();

}  // namespace korevo::calibration
