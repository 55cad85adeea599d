// The planar camera on pinned frames, written against the interfaces every
// tree since the speed baseline shares, so that scripts/bench-baseline.sh
// builds this one file into this tree's korevo-bench and into the reference
// trees' and times the same frames in each (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "korevo/desktop/run.hpp"

namespace {

using namespace korevo::desktop;

// The search world: the speed baseline's WorldConfig has no scenario (the
// search world is its only one); later trees name it (ScenarioKind::Search, 1).
template <class C>
auto search_world(C c, int) -> decltype(c.scenario = static_cast<decltype(c.scenario)>(1), C{}) {
  c.scenario = static_cast<decltype(c.scenario)>(1);
  return c;
}
template <class C>
C search_world(C c, long) {
  return c;
}

// Line (1, 0) of the search world; the camera and the last stage (black
// background, fog) spelled out, since their defaults have moved; 600 poses
// on a circle. The label is a digest of the 600 frames' luma: the same label
// in two binaries, the same frames.
void BM_planar_camera_pinned(benchmark::State& st) {
  const Scenario scenario = make_scenario(1, 0, search_world(WorldConfig{}, 0));
  CameraGeometry geometry;
  geometry.width = 160, geometry.height = 120, geometry.height_m = 0.10, geometry.tilt_deg = 12.0;
  geometry.hfov_deg = 50.0, geometry.forward_m = 0.0;
  PlanarCamera camera(scenario.world, geometry);
  ViewSettings view;
  view.background_gray = 0, view.fog = true, view.fog_start_m = 0.2, view.fog_end_m = 2.5;
  std::vector<std::uint8_t> frame(korevo::yuv420_bytes(160, 120, 160));
  const auto pose = [](int k) {
    const double a = 0.01 * (k % 600);
    return Pose{1.2 * std::cos(a), 1.2 * std::sin(a), a + M_PI / 2};
  };
  std::uint64_t digest = 14695981039346656037ull;  // FNV-1a
  for (int k = 0; k < 600; ++k) {
    camera.render_yuv420(pose(k), view, frame.data());
    for (int i = 0; i < 160 * 120; ++i) digest = (digest ^ frame[i]) * 1099511628211ull;
  }
  char label[32];
  std::snprintf(label, sizeof label, "frames %016llx", static_cast<unsigned long long>(digest));
  st.SetLabel(label);
  int k = 0;
  for (auto _ : st) {
    camera.render_yuv420(pose(k++), view, frame.data());
    benchmark::DoNotOptimize(frame.data());
  }
  st.SetItemsProcessed(st.iterations());
}

}  // namespace

BENCHMARK(BM_planar_camera_pinned)->Name("camera/planar-pinned");
