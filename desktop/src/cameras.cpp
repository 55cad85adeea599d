#include "korevo/desktop/cameras.hpp"

#include <stdexcept>

#include "korevo/desktop/gl_camera.hpp"
#include "korevo/desktop/planar_camera.hpp"

namespace korevo::desktop {

std::unique_ptr<ViewCamera> make_view_camera(const std::string& name, const World& world, const CameraGeometry& g) {
  if (name == "planar") return std::make_unique<PlanarCamera>(world, g);
  if (name == "osmesa") return std::make_unique<GlCamera>(make_osmesa_context(g.width, g.height), world, g);
  throw std::invalid_argument("unknown camera '" + name + "' (planar or osmesa)");
}

}  // namespace korevo::desktop
