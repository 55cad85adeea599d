// korevo-test-frames OUTDIR: writes the frames the command tests evaluate on:
// camera-like line images and noise as PGM, and one raw YUV420 frame.
#include <cstdio>
#include <string>
#include <vector>

#include "../core/test_support.hpp"
#include "korevo/core/yuv420.hpp"

namespace {

bool write(const std::string& path, const std::string& header, const std::vector<std::uint8_t>& data) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(header.data(), 1, header.size(), f) == header.size() &&
                  std::fwrite(data.data(), 1, data.size(), f) == data.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: korevo-test-frames OUTDIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  korevo::test::TestRng rng(2026);
  const int w = 160, h = 120;
  for (int i = 0; i < 3; ++i)
    if (!write(dir + "/line" + std::to_string(i) + ".pgm", "P5\n160 120\n255\n", korevo::test::line_image(rng, w, h)))
      return 1;
  std::vector<std::uint8_t> noise(w * h);
  for (auto& v : noise) v = static_cast<std::uint8_t>(rng.range(0, 255));
  if (!write(dir + "/noise.pgm", "P5\n# uniform noise\n160 120\n255\n", noise)) return 1;
  std::vector<std::uint8_t> yuv = korevo::test::line_image(rng, w, h);
  yuv.resize(korevo::yuv420_bytes(w, h, w), 128);  // neutral chroma
  if (!write(dir + "/line.yuv", "", yuv)) return 1;
  return 0;
}
