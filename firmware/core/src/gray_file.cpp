#include "korevo/core/gray_file.hpp"

#include <cstdio>
#include <iterator>

#include "korevo/core/yuv420.hpp"

namespace korevo {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Next header integer of a PGM, skipping whitespace and '#' comments.
bool pgm_int(const std::vector<std::uint8_t>& b, std::size_t& i, int& out) {
  for (;;) {
    while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\n' || b[i] == '\r')) ++i;
    if (i < b.size() && b[i] == '#') {
      while (i < b.size() && b[i] != '\n') ++i;
      continue;
    }
    break;
  }
  long v = 0;
  const std::size_t start = i;
  while (i < b.size() && b[i] >= '0' && b[i] <= '9' && i - start < 7) v = v * 10 + (b[i++] - '0');
  if (i == start) return false;
  out = static_cast<int>(v);
  return true;
}

}  // namespace

bool parse_gray_file(std::string_view bytes, const std::string& path, int yuv_width, int yuv_height, GrayImage& out,
                     Error& err) {
  const std::vector<std::uint8_t> b(bytes.begin(), bytes.end());
  if (ends_with(path, ".yuv")) {
    const std::size_t need = yuv420_bytes(yuv_width, yuv_height, yuv_width);
    if (b.size() != need)
      return failure(err, {path, 0, 0,
                           "a " + std::to_string(yuv_width) + "x" + std::to_string(yuv_height) + " YUV420 frame has " +
                               std::to_string(need) + " bytes, this file " + std::to_string(b.size())});
    out.width = yuv_width;
    out.height = yuv_height;
    out.pixels.assign(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(yuv_width) * yuv_height);
    return true;
  }
  if (b.size() < 2 || b[0] != 'P' || b[1] != '5')
    return failure(err, {path, 0, 0, "not a binary PGM (P5) or .yuv frame"});
  std::size_t i = 2;
  int w = 0, h = 0, maxval = 0;
  if (!pgm_int(b, i, w) || !pgm_int(b, i, h) || !pgm_int(b, i, maxval))
    return failure(err, {path, 0, 0, "malformed PGM header"});
  if (w < 1 || h < 1 || w > 4096 || h > 4096) return failure(err, {path, 0, 0, "PGM size out of range"});
  if (maxval != 255) return failure(err, {path, 0, 0, "only 8-bit PGM (maxval 255) is supported"});
  ++i;  // the single whitespace after maxval
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (b.size() < i + n) return failure(err, {path, 0, 0, "PGM truncated"});
  out.width = w;
  out.height = h;
  out.pixels.assign(b.begin() + static_cast<std::ptrdiff_t>(i), b.begin() + static_cast<std::ptrdiff_t>(i + n));
  return true;
}

}  // namespace korevo
