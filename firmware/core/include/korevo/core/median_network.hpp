#pragma once
// Median selection networks built at compile time.
//
// Start from Batcher's odd-even merge sort on P = 2^m >= n wires, the n inputs
// padded with -inf and +inf so that the median of the inputs lands on a known
// output wire. Compare-exchanges that involve a pad are resolved at build time
// (they only relabel wires), and a backward liveness pass keeps only what the
// median depends on: a full compare-exchange, or just its min or its max half.
// The steps work in place on the n input slots, so the network is straight-line
// code over n values that the compiler keeps in registers and vectorises across
// pixels. Batcher's network sorts every input, so the pruned one is correct by
// construction; the tests check it exhaustively (0-1 principle) anyway.
#include <cstdint>

namespace korevo::median_net {

enum class Kind : std::uint8_t { Exchange, MinOnly, MaxOnly };

struct Step {
  std::uint8_t a, b;  // slots: a receives min(a, b), b receives max(a, b)
  Kind kind;
};

template <int N>
struct Network {
  static constexpr int kInputs = N;
  static constexpr int kCapacity = 600;
  Step steps[kCapacity]{};
  int count = 0;
  int out = 0;         // slot of the median after all steps
  int rank_slot[N]{};  // slot of each rank after all steps (meaningful for sorts)
  constexpr int min_max_ops() const {
    int n = 0;
    for (int i = 0; i < count; ++i) n += steps[i].kind == Kind::Exchange ? 2 : 1;
    return n;
  }
};

constexpr int next_pow2(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

// Batcher's odd-even merge sort from run length `first_run` on, over P wires
// labelled by slot_of (input slots, or pads), pruned to the steps the wanted
// output wires depend on. Runs of length first_run must already be sorted.
template <int N, int P>
constexpr Network<N> prune_batcher(int (&slot_of)[P], int first_run, const bool (&wanted_wire)[P]) {
  constexpr int kNegInf = -1, kPosInf = -2;
  struct Raw {
    int a, b;
  };
  Raw raw[1400]{};
  int raw_count = 0;
  auto exchange = [&](int i, int j) {  // min to wire i, max to wire j
    const int a = slot_of[i], b = slot_of[j];
    if (a == kNegInf || b == kPosInf) return;  // already in order
    if (a == kPosInf || b == kNegInf) {        // reversed: relabel
      slot_of[i] = b;
      slot_of[j] = a;
      return;
    }
    raw[raw_count++] = {a, b};  // slot a takes the min, slot b the max
  };
  // Iterative form (Knuth 5.3.4, exercise 12).
  for (int p = first_run; p < P; p *= 2)
    for (int k = p; k >= 1; k /= 2)
      for (int j = k % p; j + k < P; j += 2 * k)
        for (int i = 0; i < k && i + j + k < P; ++i)
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) exchange(i + j, i + j + k);

  Network<N> net;
  bool live[N]{};  // backward liveness over the slots
  for (int w = 0; w < P; ++w)
    if (wanted_wire[w] && slot_of[w] >= 0) live[slot_of[w]] = true;
  for (int w = 0, r = 0; w < P; ++w)
    if (slot_of[w] >= 0) net.rank_slot[r++] = slot_of[w];
  Kind kind[1400]{};
  bool keep[1400]{};
  for (int s = raw_count - 1; s >= 0; --s) {
    const int a = raw[s].a, b = raw[s].b;
    if (!live[a] && !live[b]) continue;
    keep[s] = true;
    kind[s] = live[a] && live[b] ? Kind::Exchange : live[a] ? Kind::MinOnly : Kind::MaxOnly;
    live[a] = live[b] = true;
  }
  for (int s = 0; s < raw_count; ++s)
    if (keep[s])
      net.steps[net.count++] = {static_cast<std::uint8_t>(raw[s].a), static_cast<std::uint8_t>(raw[s].b), kind[s]};
  return net;
}

// The median of N unsorted values.
template <int N>
constexpr Network<N> build() {
  static_assert(N >= 1 && N <= 64 && N % 2 == 1, "odd window sizes up to 7x7");
  constexpr int P = next_pow2(N);
  constexpr int kLowPads = (P - N) / 2;
  int slot_of[P]{};
  for (int i = 0; i < P; ++i) slot_of[i] = i < kLowPads ? -1 : (i < kLowPads + N ? i - kLowPads : -2);
  bool wanted[P]{};
  wanted[kLowPads + (N - 1) / 2] = true;
  Network<N> net = prune_batcher<N, P>(slot_of, 1, wanted);
  net.out = net.rank_slot[(N - 1) / 2];
  return net;
}

// A full sort of N values: rank_slot[r] holds the r-th smallest afterwards.
template <int N>
constexpr Network<N> build_sort() {
  constexpr int P = next_pow2(N);
  int slot_of[P]{};
  for (int i = 0; i < P; ++i) slot_of[i] = i < N ? i : -2;
  bool wanted[P]{};
  for (int i = 0; i < P; ++i) wanted[i] = true;
  return prune_batcher<N, P>(slot_of, 1, wanted);
}

// Ranks First..Last of C sorted columns of K values (slot c * K + r holds the
// r-th smallest of column c): rank_slot[First..Last] name their slots. Two
// neighbouring K x K windows share K - 1 columns, and only K + 1 ranks of
// those K (K - 1) values can be either window's median (see MedianPairs in
// kernels/median_avx2.cpp), so the pair merges them once.
template <int C, int K, int First, int Last>
constexpr Network<C * K> build_columns_ranks() {
  static_assert(0 <= First && First <= Last && Last < C * K);
  constexpr int N = C * K, R = next_pow2(K), P = R * next_pow2(C);
  int slot_of[P]{};
  for (int c = 0; c < P / R; ++c)
    for (int r = 0; r < R; ++r) slot_of[c * R + r] = (c < C && r < K) ? c * K + r : -2;  // +inf pads keep runs sorted
  bool wanted[P]{};
  for (int w = First; w <= Last; ++w) wanted[w] = true;  // no -inf pads: rank w is wire w
  return prune_batcher<N, P>(slot_of, R, wanted);
}

// The median of K * K values given as K sorted columns: slot c * K + r holds
// the r-th smallest of column c. Merging sorted columns needs fewer steps than
// sorting, and the column sorts are shared by the K windows that contain a
// column.
template <int K>
constexpr Network<K * K> build_columns_median() {
  constexpr int m = (K * K - 1) / 2;
  Network<K* K> net = build_columns_ranks<K, K, m, m>();
  net.out = net.rank_slot[m];
  return net;
}

// The median of two sorted runs: slots 0..A-1 and A..A+B-1, A + B odd.
template <int A, int B>
constexpr Network<A + B> build_runs_median() {
  static_assert((A + B) % 2 == 1);
  constexpr int R = next_pow2(A > B ? A : B), P = 2 * R;
  int slot_of[P]{};
  for (int r = 0; r < R; ++r) {
    slot_of[r] = r < A ? r : -2;
    slot_of[R + r] = r < B ? A + r : -2;
  }
  bool wanted[P]{};
  wanted[(A + B - 1) / 2] = true;
  Network<A + B> net = prune_batcher<A + B, P>(slot_of, R, wanted);
  net.out = net.rank_slot[(A + B - 1) / 2];
  return net;
}

}  // namespace korevo::median_net
