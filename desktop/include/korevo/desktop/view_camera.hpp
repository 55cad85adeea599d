#pragma once
// The robot's camera in the simulated world, whatever renders it: the planar
// camera (ray-plane homography, the default for evolution) or the OSMesa
// camera (rasterised geometry). Both deliver YUV420 frames as the real camera
// does, so the same pipeline reads them.
#include <cstdint>

#include "korevo/config/config.hpp"

namespace korevo::desktop {

// Defaults: the robot description's camera (config/config.hpp holds them
// and their meanings; robot_model() fills these from a description).
struct CameraGeometry {
  int width = config::CameraDescription{}.width, height = config::CameraDescription{}.height;
  double height_m = config::CameraDescription{}.height_m;  // lens above the floor
  double tilt_deg = config::CameraDescription{}.tilt_deg;  // optical axis below the horizontal
  double hfov_deg = config::CameraDescription{}.hfov_deg;  // horizontal field of view
  double forward_m = 0.0;                                  // lens ahead of the robot's centre
};

struct Pose {
  double x = 0, y = 0, heading = 0;  // metres, radians (0 = east, counter-clockwise)
};

// What one stage of the world looks like to the camera; stage_view
// (world.hpp) builds it from the world's settings.
struct ViewSettings {
  int background_gray = 128;  // WorldConfig::background_gray_medium or _black
  bool fog = false;
  double fog_start_m = 0.2;    // depth where the fog begins (no blending nearer)
  double fog_end_m = 2.5;      // depth where only the background remains
  double camera_noise_sd = 0;  // gray levels a pixel, added when the noise envelope is on
};

class ViewCamera {
 public:
  virtual ~ViewCamera() = default;
  // Renders the view from `pose` as a YUV420 frame of
  // yuv420_bytes(width, height, width) bytes: BT.601 video-range luma from
  // the gray scene, neutral chroma.
  virtual void render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) = 0;
  virtual const CameraGeometry& geometry() const = 0;
};

// Integer BT.601 video-range luma of a gray level: Y = 16 + 219 g / 255.
constexpr std::uint8_t bt601_luma(int gray) {
  return static_cast<std::uint8_t>(((66 + 129 + 25) * gray + 128) / 256 + 16);
}

// Turns a gray view in the first width * height bytes of `frame` into a
// YUV420 frame in place: BT.601 luma, neutral chroma.
void gray_to_yuv420(std::uint8_t* frame, int width, int height);

}  // namespace korevo::desktop
