#include "korevo/desktop/view_camera.hpp"

#include <algorithm>

#include "korevo/core/yuv420.hpp"

namespace korevo::desktop {

// Compiled for AVX2 as well where the loader can choose (every frame of
// every run passes here).
#if defined(__x86_64__) && defined(__linux__)
__attribute__((target_clones("avx2", "default")))
#endif
void gray_to_yuv420(std::uint8_t* frame, int width, int height) {
  const int n = width * height;
  for (int i = 0; i < n; ++i) frame[i] = bt601_luma(frame[i]);
  std::fill(frame + n, frame + yuv420_bytes(width, height, width), std::uint8_t{128});
}

}  // namespace korevo::desktop
