// korevo-cost-harness: runs one program REPS times on a synthetic camera-like
// image of W x H, for counting executed instructions under qemu-arm (see
// korevo-estimate-profile). With "--readout" it times set_image instead.
// Prints a checksum to stderr so that nothing is optimised away; stdout stays
// free for qemu's log.
//   korevo-cost-harness EXPRESSION W H REPS
//   korevo-cost-harness --readout W H REPS
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"

namespace {

// Light floor with dark spots and a dark diagonal line, with noise: the data
// the interpreter meets on the robot (data-dependent paths such as STDV's
// search and division see realistic values).
std::vector<std::uint8_t> camera_like(int w, int h) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h);
  std::uint32_t s = 12345;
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

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: korevo-cost-harness EXPRESSION|--readout W H REPS\n");
    return 2;
  }
  const int w = std::atoi(argv[2]), h = std::atoi(argv[3]), reps = std::atoi(argv[4]);
  const std::vector<std::uint8_t> img = camera_like(w, h);
  auto interp = std::make_unique<korevo::Interpreter>(korevo::CostProfile{});
  if (!interp->set_image(img.data(), w, h, w)) {
    std::fprintf(stderr, "image size out of range\n");
    return 1;
  }
  long long checksum = 0;
  if (std::strcmp(argv[1], "--readout") == 0) {
    for (int r = 0; r < reps; ++r) checksum += interp->set_image(img.data(), w, h, w);
  } else {
    auto p = std::make_unique<korevo::Program>();
    korevo::LoadError err;
    if (!korevo::parse_expression(argv[1], *p, err)) {
      std::fprintf(stderr, "%s\n", err.to_string("expression").c_str());
      return 1;
    }
    for (int r = 0; r < reps; ++r) {
      const korevo::EvalResult res = interp->run(*p);
      checksum += res.omega + res.v;
    }
  }
  std::fprintf(stderr, "checksum %lld\n", checksum);
  return 0;
}
