#pragma once
// A synthetic camera-like gray image: light floor with dark spots, a dark
// diagonal line and noise. The data the interpreter meets on the robot, so
// that data-dependent paths (STDV, division) see realistic values. Used by the
// cost harness, robot calibration and the benchmarks; seeded for repeatability.
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace korevo::calibration {

inline std::vector<std::uint8_t> camera_like_frame(int w, int h, std::uint32_t seed) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h);
  std::uint32_t s = seed;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      s = s * 1664525u + 1013904223u;
      int v = 180 + static_cast<int>((s >> 24) % 25) - 12;
      if ((x * 7 + y * 13) % 97 < 9) v -= 40;
      if (std::abs(x - w / 3 - y / 2) < 3) v = 25;
      img[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>(v);
    }
  return img;
}

}  // namespace korevo::calibration
