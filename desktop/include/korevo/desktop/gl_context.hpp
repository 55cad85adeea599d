#pragma once
// An off-screen OpenGL context with a colour buffer, behind an interface so
// the renderer does not depend on how the context is made: OSMesa today
// (Debian 12's Mesa 22.3); Mesa 25.1 removed OSMesa, and an EGL surfaceless
// context with a framebuffer object is its successor.
#include <cstdint>
#include <memory>
#include <string>

namespace korevo::desktop {

class OffscreenGlContext {
 public:
  virtual ~OffscreenGlContext() = default;
  // Binds the context and its width x height colour buffer to this thread.
  virtual void make_current() = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // What was made: "OSMesa 22.3.6, llvmpipe ..." and the like.
  virtual std::string description() const = 0;
};

// A compatibility-profile context of at least OpenGL 3.0 (GLSL 1.30).
// Throws std::runtime_error when none can be made.
std::unique_ptr<OffscreenGlContext> make_osmesa_context(int width, int height);

}  // namespace korevo::desktop
