#pragma once
// A run seen from above, like figure 6 of the paper: the floor and its line,
// the segments the robot visited, its path and its start.
#include <string>
#include <vector>

#include "korevo/desktop/simulation.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

// Writes a colour PNG at `pixels_per_m`: visited segments green, the path
// red, the start a blue disc with a stroke along the initial heading, and a
// legend at the top left that says so (with the count of segments visited).
bool save_top_view(const std::string& path, const World& world, const std::vector<bool>& visited,
                   const std::vector<TrajectoryPoint>& trajectory, const Pose& start, double pixels_per_m, Error& err);

}  // namespace korevo::desktop
