#pragma once
// Frames the robot captured beside frames the twin rendered: gray levels of
// the floor, the spots and the line, the pixel noise and the edges'
// sharpness, and the world settings that would bring the twin's frames to
// the robot's (korevo compare-frames; docs/calibration.md).
#include <string>
#include <vector>

#include "korevo/core/gray_file.hpp"
#include "korevo/desktop/simulation.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

// Measured on the lower half of each frame: the floor near the robot, where
// a line follower looks, below the background and the fog of the distance.
struct FrameStats {
  double floor = 0, spots = 0, line = 0;  // gray levels
  double line_share = 0;                  // of the pixels
  double noise = 0;                       // sd of the pixel noise, gray levels
  double sharpness = 0;                   // the strongest edges' gradient over the floor-line contrast
};
FrameStats measure_frames(const std::vector<GrayImage>& frames);

struct FrameComparison {
  FrameStats robot, twin;
  // Suggested settings, from the twin's current ones.
  int floor_gray = 0, spot_gray_min = 0, spot_gray_max = 0, line_gray = 0;
  double camera_noise_sd = 0;  // to add to the twin's frames
  double blur_sigma = 0;       // of the Gaussian that matches the edges (0: none)
};
FrameComparison compare_frames(const std::vector<GrayImage>& robot, const std::vector<GrayImage>& twin,
                               const WorldConfig& current);

// A world file's text with the suggested settings written in (floor.gray,
// spots.gray_min and gray_max, line.gray, camera.noise_sd), its other lines
// kept; `source` is named in each changed line's note.
std::string with_frame_fit(const std::string& world_text, const FrameComparison& fit, const std::string& source);

// `count` frames of the twin's world, from poses a little behind points
// along its line, facing along it with a seeded turn of up to +-0.3 rad (what
// a line follower sees).
std::vector<GrayImage> render_line_views(const World& world, ViewCamera& camera, const ViewSettings& view, int count,
                                         std::uint64_t seed);

}  // namespace korevo::desktop
