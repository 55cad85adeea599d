#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "korevo/desktop/gl_context.hpp"

namespace korevo::desktop {
namespace {

class OsmesaContext final : public OffscreenGlContext {
 public:
  OsmesaContext(int w, int h) : w_(w), h_(h), buffer_(static_cast<std::size_t>(w) * h * 4) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           0,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.0 compatibility context");
    make_current();
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_))
      throw std::runtime_error("OSMesa: cannot make the context current");
  }
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::string description() const override {
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return std::string("OSMesa, OpenGL ") + (version ? version : "?") + ", " + (renderer ? renderer : "?");
  }

 private:
  int w_, h_;
  std::vector<unsigned char> buffer_;
  OSMesaContext ctx_ = nullptr;
};

}  // namespace

std::unique_ptr<OffscreenGlContext> make_osmesa_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace korevo::desktop
