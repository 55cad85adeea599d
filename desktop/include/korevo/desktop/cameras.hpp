#pragma once
// Choosing a camera by name: "planar" or "osmesa".
#include <memory>
#include <string>

#include "korevo/desktop/view_camera.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

// Throws std::invalid_argument for an unknown name, std::runtime_error when
// the renderer cannot start.
std::unique_ptr<ViewCamera> make_view_camera(const std::string& name, const World& world, const CameraGeometry& geometry);

}  // namespace korevo::desktop
