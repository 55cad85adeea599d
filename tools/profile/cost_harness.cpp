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
#include "korevo/calibration/camera_like_frame.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: korevo-cost-harness EXPRESSION|--readout W H REPS\n");
    return 2;
  }
  const int w = std::atoi(argv[2]), h = std::atoi(argv[3]), reps = std::atoi(argv[4]);
  const std::vector<std::uint8_t> img = korevo::calibration::camera_like_frame(w, h, 12345);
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
    korevo::Error err;
    if (!korevo::parse_expression(argv[1], *p, err, "expression")) {
      std::fprintf(stderr, "%s\n", err.to_string().c_str());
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
