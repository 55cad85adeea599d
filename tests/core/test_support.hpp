#pragma once
// Helpers shared by the core's tests: programs from text, images, a
// deterministic random source that needs nothing beyond the core.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/program.hpp"

namespace korevo::test {

// A tiny deterministic generator (SplitMix64) for test data.
struct TestRng {
  std::uint64_t s;
  explicit TestRng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int range(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
};

struct Matrix {
  int w = 0, h = 0;
  std::vector<Elem> v;
  Elem at(int x, int y) const { return v[static_cast<std::size_t>(y) * w + x]; }
};

Matrix random_matrix(TestRng& rng, int w, int h, int lo, int hi);
// A camera-like gray image: light floor with darker spots and a dark line.
std::vector<std::uint8_t> line_image(TestRng& rng, int w, int h);

// Parses one expression or fails the calling test.
std::unique_ptr<Program> program(const std::string& expr);

// An empty cost profile in which each entry costs its index + 1 base cycles and
// one cycle a pixel, so that the cycles tell which entries ran.
CostProfile counting_profile();

// Expressions that together use every signature of the primitive set.
const std::vector<std::string>& every_signature_programs();

}  // namespace korevo::test
