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

#include "korevo/desktop/view_camera.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

class PlanarCamera final : public ViewCamera {
 public:
  PlanarCamera(const World& world, const CameraGeometry& geometry, double texels_per_m = 200);

  // Renders the gray view into `gray` (width * height bytes).
  void render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) const;
  void render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) override;
  const CameraGeometry& geometry() const override { return geometry_; }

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

}  // namespace korevo::desktop
