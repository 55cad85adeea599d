#include "korevo/desktop/cameras.hpp"

#include <algorithm>
#include <stdexcept>

#include "korevo/core/yuv420.hpp"

#include "korevo/desktop/gl_camera.hpp"
#include "korevo/desktop/planar_camera.hpp"

namespace korevo::desktop {

std::unique_ptr<ViewCamera> make_view_camera(const std::string& name, const World& world, const CameraGeometry& g) {
  if (name == "planar") return std::make_unique<PlanarCamera>(world, g);
  if (name == "osmesa") return std::make_unique<GlCamera>(make_osmesa_context(g.width, g.height), world, g);
  throw std::invalid_argument("unknown camera '" + name + "' (planar or osmesa)");
}

void gray_to_yuv420(std::uint8_t* frame, int width, int height) {
  const int n = width * height;
  for (int i = 0; i < n; ++i) frame[i] = bt601_luma(frame[i]);
  std::fill(frame + n, frame + yuv420_bytes(width, height, width), std::uint8_t{128});
}

}  // namespace korevo::desktop
