// The two cameras: 160x120 YUV420 frames a second, one thread, from poses
// that move across a seeded world; and the camera noise the envelope adds
// to a frame's luma (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/gl_camera.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "korevo/desktop/simulation.hpp"

namespace {

void render_loop(benchmark::State& st, korevo::desktop::ViewCamera& camera) {
  using namespace korevo::desktop;
  ViewSettings view;
  view.fog = st.range(0) != 0;
  std::vector<std::uint8_t> frame(korevo::yuv420_bytes(160, 120, 160));
  int k = 0;
  for (auto _ : st) {
    const double a = 0.01 * (k++ % 600);
    camera.render_yuv420(Pose{1.2 * std::cos(a), 1.2 * std::sin(a), a + M_PI / 2}, view, frame.data());
    benchmark::DoNotOptimize(frame.data());
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_planar_camera(benchmark::State& st) {
  using namespace korevo::desktop;
  const World world = generate_world(4);
  PlanarCamera camera(world, CameraGeometry{});
  render_loop(st, camera);
}

void BM_planar_camera_portable(benchmark::State& st) {
  using namespace korevo::desktop;
  const World world = generate_world(4);
  PlanarCamera camera(world, CameraGeometry{}, 200, PlanarCamera::Kernel::Portable);
  render_loop(st, camera);
}

void BM_osmesa_camera(benchmark::State& st) {
  using namespace korevo::desktop;
  const World world = generate_world(4);
  GlCamera camera(make_osmesa_context(160, 120), world, CameraGeometry{});
  render_loop(st, camera);
}

// The envelope's camera noise on a 160x120 luma plane at the paper world's
// sd (2 gray levels: scale 5/256), one frame's stream an iteration.
void BM_camera_noise(benchmark::State& st) {
  std::vector<std::uint8_t> luma(160 * 120, 128);
  std::uint64_t frame = 0;
  for (auto _ : st) {
    korevo::Rng rng = korevo::Rng::derive(7, 2, frame++);
    korevo::desktop::add_camera_noise(luma.data(), 160 * 120, 5, rng);
    benchmark::DoNotOptimize(luma.data());
  }
  st.SetItemsProcessed(st.iterations());
}
}  // namespace

BENCHMARK(BM_planar_camera)->Name("camera/planar")->Arg(0)->Arg(1);
BENCHMARK(BM_planar_camera_portable)->Name("camera/planar-portable")->Arg(0)->Arg(1);
BENCHMARK(BM_camera_noise)->Name("camera/noise");
BENCHMARK(BM_osmesa_camera)->Name("camera/osmesa")->Arg(0)->Arg(1);
