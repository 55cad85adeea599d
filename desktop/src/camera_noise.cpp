// The noise envelope's camera noise (declared in simulation.hpp): pixel i
// gets the triangular deviate from bytes 2i and 2i + 1 of the frame's stream.
//
// The stream is serial, and drawing it was most of the cost (4,800 draws a
// 160x120 frame). xoshiro256's state update is linear over GF(2), so the
// state some J draws ahead is a 256 x 256 bit matrix times the state: with
// AVX2 the frame's draws are cut into four runs of J, each started at its
// own jumped state and drawn in one 64-bit vector lane. The draws, and so
// the frames, are the stream's own, bit for bit (the test holds the whole
// function to its definition).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "korevo/desktop/simulation.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define KOREVO_NOISE_AVX2 1
#include <immintrin.h>
#else
#define KOREVO_NOISE_AVX2 0
#endif

namespace korevo::desktop {
namespace {

// Pixels [0, n) from their draws' bytes, as the definition says.
void noise_pixels(std::uint8_t* y, const std::uint8_t* bytes, int n, int scale_q8) {
  for (int i = 0; i < n; ++i) {
    const int tri = bytes[2 * i] + bytes[2 * i + 1] - 255;
    const int offset = (tri * scale_q8 + (tri >= 0 ? 128 : -128)) / 256;
    y[i] = static_cast<std::uint8_t>(std::clamp(y[i] + offset, 16, 235));
  }
}

// The portable way: a block's draws, then its pixels, which do not depend on
// one another (the compiler vectorises them).
void add_camera_noise_portable(std::uint8_t* luma, int pixels, int scale_q8, Rng& rng) {
  constexpr int kBlock = 256;  // pixels; a multiple of 4, so the draws are those of 4 pixels at a time
  std::uint8_t bytes[2 * kBlock];
  for (int start = 0; start < pixels; start += kBlock) {
    const int n = std::min(kBlock, pixels - start);
    for (int d = 0; d < (n + 3) / 4; ++d) {
      const std::uint64_t bits = rng.next();
      for (int k = 0; k < 8; ++k) bytes[8 * d + k] = static_cast<std::uint8_t>(bits >> (8 * k));
    }
    noise_pixels(luma + start, bytes, n, scale_q8);
  }
}

#if KOREVO_NOISE_AVX2

using State = std::array<std::uint64_t, 4>;

// x -> M x for a linear map of xoshiro256's state, kept as the images of
// the 256 unit states.
class StateMap {
 public:
  static StateMap identity() {
    StateMap m;
    for (int k = 0; k < 256; ++k) m.image_[k][k / 64] = std::uint64_t{1} << (k % 64);
    return m;
  }
  static StateMap one_draw() {
    StateMap m;
    for (int k = 0; k < 256; ++k) {
      std::uint64_t s[4] = {0, 0, 0, 0};
      s[k / 64] = std::uint64_t{1} << (k % 64);
      Rng r;
      r.set_state(s);
      r.next();
      std::copy(r.state(), r.state() + 4, m.image_[k].begin());
    }
    return m;
  }
  State apply(const State& x) const {
    State out{0, 0, 0, 0};
    for (int k = 0; k < 256; ++k) {  // without a branch: the bits are random
      const std::uint64_t mask = 0 - ((x[k / 64] >> (k % 64)) & 1);
      for (int w = 0; w < 4; ++w) out[w] ^= image_[k][w] & mask;
    }
    return out;
  }
  // (this after b) x = this(b(x)).
  StateMap after(const StateMap& b) const {
    StateMap m;
    for (int k = 0; k < 256; ++k) m.image_[k] = apply(b.image_[k]);
    return m;
  }

 private:
  std::array<State, 256> image_{};
};

// The map of `draws` draws, made once per count (a camera has one).
const StateMap& jump_of(int draws) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<const StateMap>> made;
  thread_local int last_draws = -1;
  thread_local const StateMap* last = nullptr;
  if (draws == last_draws) return *last;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = made[draws];
  if (!slot) {
    StateMap power = StateMap::identity(), base = StateMap::one_draw();
    for (int n = draws; n > 0; n >>= 1) {
      if (n & 1) power = base.after(power);
      if (n > 1) base = base.after(base);
    }
    slot = std::make_unique<const StateMap>(power);
  }
  last_draws = draws;
  last = slot.get();
  return *last;
}

__attribute__((target("avx2"))) inline __m256i rotl64(__m256i x, int k) {
  return _mm256_or_si256(_mm256_slli_epi64(x, k), _mm256_srli_epi64(x, 64 - k));
}

// Draws [0, total) into out: lane j draws [j * run, (j + 1) * run) (lane 3 up
// to total) from the state jumped j * run ahead; `rng` ends as after total.
__attribute__((target("avx2"))) void draw_in_four_lanes(Rng& rng, std::uint64_t* out, int total) {
  const int run = ((total + 3) / 4 + 3) & ~3;  // a multiple of 4, for the transposes below
  const int last_run = total - 3 * run;        // lane 3's share, at least 1 (total >= 64)
  const StateMap& jump = jump_of(run);
  State lane[4];
  std::copy(rng.state(), rng.state() + 4, lane[0].begin());
  for (int j = 1; j < 4; ++j) lane[j] = jump.apply(lane[j - 1]);
  __m256i s[4];
  for (int w = 0; w < 4; ++w)
    s[w] = _mm256_setr_epi64x(static_cast<long long>(lane[0][w]), static_cast<long long>(lane[1][w]),
                              static_cast<long long>(lane[2][w]), static_cast<long long>(lane[3][w]));
  int t = 0;
  for (; t + 4 <= last_run; t += 4) {
    __m256i r[4];
    for (int k = 0; k < 4; ++k) {  // xoshiro256** in each lane; x * 5 and x * 9 as shifts and adds
      const __m256i x5 = _mm256_add_epi64(_mm256_slli_epi64(s[1], 2), s[1]);
      const __m256i rot = rotl64(x5, 7);
      r[k] = _mm256_add_epi64(_mm256_slli_epi64(rot, 3), rot);
      const __m256i shifted = _mm256_slli_epi64(s[1], 17);
      s[2] = _mm256_xor_si256(s[2], s[0]);
      s[3] = _mm256_xor_si256(s[3], s[1]);
      s[1] = _mm256_xor_si256(s[1], s[2]);
      s[0] = _mm256_xor_si256(s[0], s[3]);
      s[2] = _mm256_xor_si256(s[2], shifted);
      s[3] = rotl64(s[3], 45);
    }
    // r[k] holds draw t + k of every lane; lane j wants draws t..t+3 together.
    const __m256i a = _mm256_unpacklo_epi64(r[0], r[1]), b = _mm256_unpackhi_epi64(r[0], r[1]);
    const __m256i c = _mm256_unpacklo_epi64(r[2], r[3]), d = _mm256_unpackhi_epi64(r[2], r[3]);
    const __m256i lanes[4] = {_mm256_permute2x128_si256(a, c, 0x20), _mm256_permute2x128_si256(b, d, 0x20),
                              _mm256_permute2x128_si256(a, c, 0x31), _mm256_permute2x128_si256(b, d, 0x31)};
    for (int j = 0; j < 4; ++j) _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + j * run + t), lanes[j]);
  }
  alignas(32) std::uint64_t words[4][4];
  for (int w = 0; w < 4; ++w) _mm256_store_si256(reinterpret_cast<__m256i*>(words[w]), s[w]);
  _mm256_zeroupper();  // scalar code follows
  // Each lane's last draws one at a time; lane 3's state is then the stream's after total.
  for (int j = 0; j < 4; ++j) {
    const std::uint64_t st[4] = {words[0][j], words[1][j], words[2][j], words[3][j]};
    Rng r;
    r.set_state(st);
    for (int u = t; u < (j < 3 ? run : last_run); ++u) out[j * run + u] = r.next();
    if (j == 3) rng = r;
  }
}

// Sixteen pixels a step in 16-bit lanes: a pixel's two bytes are one lane,
// summed by maddubs; for scale_q8 <= 256, |tri| * scale + 128 < 2^16, so
// the rounding half away from zero is (|tri| * scale + 128) >> 8 with the
// sign put back.
__attribute__((target("avx2"))) void noise_pixels_avx2(std::uint8_t* y, const std::uint8_t* bytes, int n,
                                                       int scale_q8) {
  const __m256i ones = _mm256_set1_epi8(1), offset255 = _mm256_set1_epi16(255);
  const __m256i scale = _mm256_set1_epi16(static_cast<short>(scale_q8)), half = _mm256_set1_epi16(128);
  const __m256i lo = _mm256_set1_epi16(16), hi = _mm256_set1_epi16(235);
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256i pairs = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + 2 * i));
    const __m256i tri = _mm256_sub_epi16(_mm256_maddubs_epi16(pairs, ones), offset255);
    const __m256i size = _mm256_srli_epi16(_mm256_add_epi16(_mm256_mullo_epi16(_mm256_abs_epi16(tri), scale), half), 8);
    const __m256i luma = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(y + i)));
    const __m256i out =
        _mm256_min_epi16(_mm256_max_epi16(_mm256_add_epi16(luma, _mm256_sign_epi16(size, tri)), lo), hi);
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(out, out), 0xD8);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y + i), _mm256_castsi256_si128(packed));
  }
  _mm256_zeroupper();  // GCC leaves it out before this tail call; SSE code follows
  noise_pixels(y + i, bytes + 2 * i, n - i, scale_q8);
}

#endif

}  // namespace

void add_camera_noise(std::uint8_t* luma, int pixels, int scale_q8, Rng& rng) {
#if KOREVO_NOISE_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2");
  const int draws = (pixels + 3) / 4;
  if (avx2 && draws >= 64) {
    thread_local std::vector<std::uint64_t> words;  // grows once per thread, then reused
    if (words.size() < static_cast<std::size_t>(draws)) words.resize(static_cast<std::size_t>(draws));
    draw_in_four_lanes(rng, words.data(), draws);
    // Little-endian: draw d's bytes are bytes 8d..8d+7 of the array, as the definition numbers them.
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(words.data());
    if (scale_q8 >= 0 && scale_q8 <= 256)
      noise_pixels_avx2(luma, bytes, pixels, scale_q8);
    else
      noise_pixels(luma, bytes, pixels, scale_q8);
    return;
  }
#endif
  add_camera_noise_portable(luma, pixels, scale_q8, rng);
}

}  // namespace korevo::desktop
