#pragma once
// The planar camera: the floor is a plane, so each pixel of the robot's
// camera is a ray-plane intersection (a homography) that samples a
// precomputed floor texture. The texture is a mip pyramid, sampled at the
// level nearest the pixel's footprint on the floor (bilinear between
// texels), which keeps the thin line from aliasing
// at a distance. Depth, footprint and fog are the same along a row, so they
// are computed once a row; the texel walk along the row is in 16.16 fixed
// point, about 1 ns a pixel. Above the horizon and off the floor is the background.
// Linear fog blends the scene with the background in proportion to depth
// (figure 4 of the paper). Frames are YUV420 as the real camera delivers them.
#include <cstdint>
#include <vector>

#include "korevo/desktop/view_camera.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

class PlanarCamera final : public ViewCamera {
 public:
  // The row kernel: the fastest this processor has (an AVX2 gather on x86-64)
  // or the portable one; their frames are bit-identical.
  enum class Kernel { Fastest, Portable };
  PlanarCamera(const World& world, const CameraGeometry& geometry, double texels_per_m = 200,
               Kernel kernel = Kernel::Fastest);

  // Renders the gray view into `gray` (width * height bytes).
  void render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) const;
  void render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) override;
  const CameraGeometry& geometry() const override { return geometry_; }

 private:
  // A mip level as 8-bit texels with a one-texel border that repeats the
  // edge, so bilinear taps near the floor's edge need no clamping.
  struct Level {
    int size = 0;                      // texels a side, without the border
    std::vector<std::uint8_t> texels;  // (size + 2)^2, texel (c, r) at (r + 1) * (size + 2) + c + 1
    // For the vector kernel only: at texel index i, the four bilinear taps
    // i, i + 1, i + stride and i + stride + 1 as one word (low byte first),
    // so that one gather fetches a pixel's taps (gathers are the kernel's
    // cost: two of them were half of it, measured); and the reach: the
    // chessboard distance (up to 255) from i to the nearest texel whose four
    // taps differ. Samples whose top-left taps lie nearer i than its reach
    // all read texel i's gray (the open floor, a spot's inside), so the
    // kernel fills them without sampling; the frames are the same.
    std::vector<std::uint32_t> quads;
    std::vector<std::uint8_t> reach;
  };

  // A row's depth along the optical axis, the forward part of its ray, and
  // its mip level (-1: at or above the horizon): the same for every pose.
  struct Row {
    double depth = 0, forward = 0;
    int level = -1;
  };

  CameraGeometry geometry_;
  double floor_half_, texels_per_m_;
  std::vector<Row> rows_;
  std::vector<Level> levels_;  // mip pyramid: level 0 is the full texture
  double focal_px_;
  bool avx2_ = false;
};

}  // namespace korevo::desktop
