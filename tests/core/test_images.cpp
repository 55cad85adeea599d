// Test images, with no dependency beyond the core (korevo-test-frames uses them).
#include <algorithm>

#include "test_support.hpp"

namespace korevo::test {

Matrix random_matrix(TestRng& rng, int w, int h, int lo, int hi) {
  Matrix m{w, h, std::vector<Elem>(static_cast<std::size_t>(w) * h)};
  for (Elem& e : m.v) e = static_cast<Elem>(rng.range(lo, hi));
  return m;
}

std::vector<std::uint8_t> line_image(TestRng& rng, int w, int h) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h);
  const int x0 = rng.range(0, w - 1), x1 = rng.range(0, w - 1);
  const int floor = rng.range(150, 220), line = rng.range(5, 50), width = rng.range(2, 8);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int cx = x0 + (x1 - x0) * y / h;
      int v = floor + rng.range(-12, 12);
      if ((x * 7 + y * 13) % 97 < 9) v -= 40;  // spots
      if (x >= cx - width && x <= cx + width) v = line + rng.range(-5, 5);
      img[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  return img;
}

}  // namespace korevo::test
