#pragma once
// The planar camera: the floor is a plane, so each pixel of the robot's
// camera is a ray-plane intersection (a homography) that samples a
// precomputed floor texture. The texture is a mip pyramid, sampled at the
// level that matches the pixel's footprint on the floor (bilinear between
// texels, linear between levels), which keeps the thin line from aliasing
// at a distance. Above the horizon and off the floor is the background.
// Linear fog blends the scene with the background in proportion to depth
// (figure 4 of the paper). Frames are YUV420 as the real camera delivers them.
#include <cstdint>
#include <vector>

#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

struct CameraGeometry {
  int width = 160, height = 120;
  double height_m = 0.10;   // lens above the floor
  double tilt_deg = 12.0;   // optical axis below the horizontal
  double hfov_deg = 50.0;   // horizontal field of view
  double forward_m = 0.0;   // lens ahead of the robot's centre
};

struct Pose {
  double x = 0, y = 0, heading = 0;  // metres, radians (0 = east, counter-clockwise)
};

struct ViewSettings {
  int background_gray = 128;   // WorldConfig::background_gray_medium or _black
  bool fog = false;
  double fog_start_m = 0.2;    // depth where the fog begins (no blending nearer)
  double fog_end_m = 2.5;      // depth where only the background remains
};

class PlanarCamera {
 public:
  PlanarCamera(const World& world, const CameraGeometry& geometry, double texels_per_m = 200);

  // Renders the gray view into `gray` (width * height bytes).
  void render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) const;
  // Renders a YUV420 frame (yuv420_bytes(width, height, width) bytes): BT.601
  // video-range luma from the gray scene, neutral chroma.
  void render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) const;

  const CameraGeometry& geometry() const { return geometry_; }

 private:
  // Floor gray at (x, y), blended between mip levels l0 and l1.
  double sample_levels(double x, double y, int l0, int l1, double frac) const;
  double bilinear(int level, double x, double y) const;

  CameraGeometry geometry_;
  double floor_half_, texels_per_m_;
  std::vector<std::vector<float>> levels_;  // mip pyramid: level 0 is the full texture
  std::vector<int> level_size_;
  double focal_px_;
};

// Integer BT.601 video-range luma of a gray level: Y = 16 + 219 g / 255.
constexpr std::uint8_t bt601_luma(int gray) {
  return static_cast<std::uint8_t>(((66 + 129 + 25) * gray + 128) / 256 + 16);
}

}  // namespace korevo::desktop
