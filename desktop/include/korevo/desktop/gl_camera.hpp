#pragma once
// The rasterising camera (korevo simulate --camera osmesa): the floor as a
// tessellated, textured plane drawn by OpenGL in an off-screen context, the
// background as the clear colour. A fragment shader samples the mipmapped
// floor texture (trilinear, at the level of the fragment's footprint, the
// rule the planar camera uses) and computes the linear fog per fragment from
// its depth along the optical axis, so fog is right however large the
// triangles are. An independent second rendering of the same scene: the test
// suite holds it and the planar camera together.
#include <memory>
#include <vector>

#include "korevo/desktop/gl_context.hpp"
#include "korevo/desktop/view_camera.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

class GlCamera final : public ViewCamera {
 public:
  GlCamera(std::unique_ptr<OffscreenGlContext> context, const World& world, const CameraGeometry& geometry,
           double texels_per_m = 200);
  ~GlCamera() override;
  GlCamera(const GlCamera&) = delete;
  GlCamera& operator=(const GlCamera&) = delete;

  // Renders the gray view into `gray` (width * height bytes, top row first).
  void render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray);
  void render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) override;
  const CameraGeometry& geometry() const override { return geometry_; }
  std::string description() const { return context_->description(); }

 private:
  std::unique_ptr<OffscreenGlContext> context_;
  CameraGeometry geometry_;
  double floor_half_;
  unsigned program_ = 0, texture_ = 0, vertices_ = 0, indices_ = 0;
  int index_count_ = 0;
  std::vector<std::uint8_t> rows_;  // glReadPixels' bottom-up rows
};

}  // namespace korevo::desktop
