#pragma once
// Median selection networks built at compile time.
//
// Start from Batcher's odd-even merge sort on P = 2^m >= n wires, the n inputs
// padded with -inf and +inf so that the median of the inputs lands on a known
// output wire. Compare-exchanges involving a pad are resolved at build time
// (they only rename wires), and a backward pass keeps only the min/max
// operations the median depends on. Batcher's network sorts every input, so the
// pruned network is correct by construction; the tests check it against
// std::nth_element anyway. The result is straight-line code of min/max
// operations that the compiler keeps in registers and vectorises across pixels.
#include <cstdint>

namespace korevo::median_net {

struct Step {
  std::uint16_t dst, a, b;  // value slots: dst = min(a, b) or max(a, b)
  bool is_max;
};

template <int N>
struct Network {
  static constexpr int kInputs = N;
  static constexpr int kCapacity = 1400;
  Step steps[kCapacity]{};
  int count = 0;
  int values = 0;  // value slots: inputs 0..N-1, then one per step
  int out = 0;     // slot of the median
};

constexpr int next_pow2(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

template <int N>
constexpr Network<N> build() {
  constexpr int P = next_pow2(N);
  constexpr int kLowPads = (P - N) / 2;
  constexpr int kNegInf = -1, kPosInf = -2;
  // Raw (unpruned) steps in SSA form.
  struct Raw { int dst, a, b; bool is_max; };
  Raw raw[2 * 1400]{};
  int raw_count = 0;
  int wire[P]{};
  for (int i = 0; i < P; ++i) wire[i] = i < kLowPads ? kNegInf : (i < kLowPads + N ? i - kLowPads : kPosInf);
  int next_value = N;

  auto exchange = [&](int i, int j) {  // min to i, max to j
    const int a = wire[i], b = wire[j];
    if (a == kNegInf || b == kPosInf) return;
    if (a == kPosInf || b == kNegInf) { wire[i] = b; wire[j] = a; return; }
    raw[raw_count++] = {next_value, a, b, false};
    wire[i] = next_value++;
    raw[raw_count++] = {next_value, a, b, true};
    wire[j] = next_value++;
  };
  // Batcher's odd-even merge sort, iterative form (Knuth 5.3.4, exercise 12).
  for (int p = 1; p < P; p *= 2)
    for (int k = p; k >= 1; k /= 2)
      for (int j = k % p; j + k < P; j += 2 * k)
        for (int i = 0; i < k && i + j + k < P; ++i)
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) exchange(i + j, i + j + k);

  const int median_value = wire[kLowPads + (N - 1) / 2];
  // Backward pass: keep the steps the median depends on.
  bool needed[2 * 1400 + 64]{};
  needed[median_value] = true;
  bool keep[2 * 1400]{};
  for (int s = raw_count - 1; s >= 0; --s) {
    if (!needed[raw[s].dst]) continue;
    keep[s] = true;
    needed[raw[s].a] = needed[raw[s].b] = true;
  }
  // Renumber the kept values densely.
  int remap[2 * 1400 + 64]{};
  for (int i = 0; i < N; ++i) remap[i] = i;
  Network<N> net;
  int v = N;
  for (int s = 0; s < raw_count; ++s) {
    if (!keep[s]) continue;
    remap[raw[s].dst] = v;
    net.steps[net.count++] = {static_cast<std::uint16_t>(v), static_cast<std::uint16_t>(remap[raw[s].a]),
                              static_cast<std::uint16_t>(remap[raw[s].b]), raw[s].is_max};
    ++v;
  }
  net.values = v;
  net.out = remap[median_value];
  return net;
}

}  // namespace korevo::median_net
