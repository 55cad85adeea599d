#define GL_GLEXT_PROTOTYPES 1
#include "korevo/desktop/gl_camera.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "korevo/core/yuv420.hpp"

namespace korevo::desktop {
namespace {

constexpr const char* kVertexShader = R"(#version 130
in vec2 world_xy;
uniform mat4 world_to_eye;
uniform mat4 projection;
uniform float floor_half;
out vec2 uv;
out float depth;
void main() {
  vec4 eye = world_to_eye * vec4(world_xy, 0.0, 1.0);
  depth = -eye.z;  // along the optical axis
  uv = vec2((world_xy.x + floor_half) / (2.0 * floor_half), (floor_half - world_xy.y) / (2.0 * floor_half));
  gl_Position = projection * eye;
}
)";

// The footprint rule of the planar camera: the geometric mean of the pixel's
// extent across and along the view, the elongation capped at 20.
constexpr const char* kFragmentShader = R"(#version 130
uniform sampler2D floor_texture;
uniform float texture_size;
uniform float background;
uniform float fog_start;
uniform float fog_end;
uniform int fog;
in vec2 uv;
in float depth;
void main() {
  vec2 texels = uv * texture_size;
  float a = length(dFdx(texels)), b = length(dFdy(texels));
  float lo = max(min(a, b), 1e-9), hi = max(a, b);
  float footprint = lo * sqrt(min(20.0, hi / lo));
  float lod = max(0.0, log2(max(footprint, 1e-9)));
  float g = textureLod(floor_texture, uv, lod).r * 255.0;
  if (fog != 0) {
    float k = clamp((fog_end - depth) / (fog_end - fog_start), 0.0, 1.0);
    g = k * g + (1.0 - k) * background;
  }
  gl_FragColor = vec4(g / 255.0, g / 255.0, g / 255.0, 1.0);
}
)";

unsigned compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GlCamera: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

GlCamera::GlCamera(std::unique_ptr<OffscreenGlContext> context, const World& world, const CameraGeometry& g,
                   double texels_per_m)
    : context_(std::move(context)),
      geometry_(g),
      floor_half_(world.config.floor_size_m / 2),
      rows_(static_cast<std::size_t>(g.width) * g.height) {
  if (context_->width() != g.width || context_->height() != g.height)
    throw std::invalid_argument("GlCamera: the context's size differs from the camera's");
  context_->make_current();

  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glBindAttribLocation(program_, 0, "world_xy");
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &linked);
  if (!linked) throw std::runtime_error("GlCamera: shader program does not link");

  // The floor texture, mipmapped by GL (box filter).
  const GrayImage floor = render_floor(world, texels_per_m);
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, floor.width, floor.height, 0, GL_RED, GL_UNSIGNED_BYTE, floor.pixels.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  // The floor as a grid of 10 cm cells: small triangles keep clipping at the
  // near plane and interpolation well conditioned.
  const int cells = std::max(1, static_cast<int>(std::lround(world.config.floor_size_m / 0.1)));
  std::vector<float> xy;
  for (int r = 0; r <= cells; ++r)
    for (int c = 0; c <= cells; ++c) {
      xy.push_back(static_cast<float>(-floor_half_ + 2 * floor_half_ * c / cells));
      xy.push_back(static_cast<float>(-floor_half_ + 2 * floor_half_ * r / cells));
    }
  std::vector<unsigned> idx;
  for (int r = 0; r < cells; ++r)
    for (int c = 0; c < cells; ++c) {
      const unsigned a = static_cast<unsigned>(r * (cells + 1) + c), b = a + 1, d = a + cells + 1, e = d + 1;
      idx.insert(idx.end(), {a, b, e, a, e, d});
    }
  index_count_ = static_cast<int>(idx.size());
  glGenBuffers(1, &vertices_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xy.size() * sizeof(float)), xy.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &indices_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(unsigned)), idx.data(),
               GL_STATIC_DRAW);
  glViewport(0, 0, g.width, g.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_DITHER);
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("GlCamera: OpenGL set-up failed");
}

GlCamera::~GlCamera() {
  context_->make_current();
  glDeleteBuffers(1, &indices_);
  glDeleteBuffers(1, &vertices_);
  glDeleteTextures(1, &texture_);
  glDeleteProgram(program_);
}

void GlCamera::render_gray(const Pose& pose, const ViewSettings& view, std::uint8_t* gray) {
  const CameraGeometry& g = geometry_;
  context_->make_current();
  const double tilt = g.tilt_deg * M_PI / 180, ct = std::cos(tilt), st = std::sin(tilt);
  const double ch = std::cos(pose.heading), sh = std::sin(pose.heading);
  const double cam[3] = {pose.x + g.forward_m * ch, pose.y + g.forward_m * sh, g.height_m};
  // Eye axes in world coordinates: x right (-left), y up in the image, -z the optical axis.
  const double ex[3] = {sh, -ch, 0}, ey[3] = {st * ch, st * sh, ct}, ez[3] = {-ct * ch, -ct * sh, st};
  const double* axes[3] = {ex, ey, ez};
  float world_to_eye[16] = {};
  for (int i = 0; i < 3; ++i) {
    const double* a = axes[i];
    world_to_eye[i * 4 + 0] = static_cast<float>(a[0]);
    world_to_eye[i * 4 + 1] = static_cast<float>(a[1]);
    world_to_eye[i * 4 + 2] = static_cast<float>(a[2]);
    world_to_eye[i * 4 + 3] = static_cast<float>(-(a[0] * cam[0] + a[1] * cam[1] + a[2] * cam[2]));
  }
  world_to_eye[15] = 1;
  const double focal = (g.width / 2.0) / std::tan(g.hfov_deg * M_PI / 360), near = 0.01, far = 100;
  float projection[16] = {};
  projection[0] = static_cast<float>(2 * focal / g.width);
  projection[5] = static_cast<float>(2 * focal / g.height);
  projection[10] = static_cast<float>(-(far + near) / (far - near));
  projection[11] = static_cast<float>(-2 * far * near / (far - near));
  projection[14] = -1;

  const float bg = static_cast<float>(std::clamp(view.background_gray, 0, 255));
  glClearColor(bg / 255, bg / 255, bg / 255, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "world_to_eye"), 1, GL_TRUE, world_to_eye);
  glUniformMatrix4fv(glGetUniformLocation(program_, "projection"), 1, GL_TRUE, projection);
  glUniform1f(glGetUniformLocation(program_, "floor_half"), static_cast<float>(floor_half_));
  GLint size = 0;
  glBindTexture(GL_TEXTURE_2D, texture_);
  glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_WIDTH, &size);
  glUniform1f(glGetUniformLocation(program_, "texture_size"), static_cast<float>(size));
  glUniform1f(glGetUniformLocation(program_, "background"), bg);
  glUniform1f(glGetUniformLocation(program_, "fog_start"), static_cast<float>(view.fog_start_m));
  glUniform1f(glGetUniformLocation(program_, "fog_end"), static_cast<float>(view.fog_end_m));
  glUniform1i(glGetUniformLocation(program_, "fog"), view.fog ? 1 : 0);
  glUniform1i(glGetUniformLocation(program_, "floor_texture"), 0);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, g.width, g.height, GL_RED, GL_UNSIGNED_BYTE, rows_.data());
  for (int v = 0; v < g.height; ++v)  // GL's rows are bottom-up
    std::copy_n(rows_.data() + static_cast<std::size_t>(g.height - 1 - v) * g.width, g.width,
                gray + static_cast<std::size_t>(v) * g.width);
}

void GlCamera::render_yuv420(const Pose& pose, const ViewSettings& view, std::uint8_t* frame) {
  render_gray(pose, view, frame);
  gray_to_yuv420(frame, geometry_.width, geometry_.height);
}

}  // namespace korevo::desktop
