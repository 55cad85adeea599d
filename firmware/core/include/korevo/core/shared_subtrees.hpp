#pragma once
// A speed lever for the desktop: within one frame, a matrix operation whose
// operator, parameters and inputs equal one already computed is not computed
// again; its result is reused. Equal means equal in value, not only in
// writing: two STDV of IMAGE whose window arguments differ but give the same
// window side are one computation, as are repeated subtrees, and CONV masks
// are compared by their coefficients. Every operation is still charged its
// cycles, because the robot runs the program as written: omega, V and robot
// time are bit-identical with the lever on or off
// (tests/core/test_shared_subtrees.cpp, and the evolution's checkpoints in
// tests/commands/evolve.sh).
//
// How: each matrix value of the frame gets a value number, the index of its
// key (operator signature, parameters, the value numbers of its matrix
// inputs) in a table of the frame's keys; the results of the costly
// operators (window filters, CONV, DIV) are computed straight into one of
// kMaxKept buffers and kept there for reuse, first come first kept. Cheap
// ones (elementwise, THRESH, EXTRACT) are recomputed: about as fast as
// reading a kept result, they would take the few buffers from costly ones.
//
// The scalars of matrices are shared by structure: a CoGH, CoGV or MMEAN
// subtree holding no WRITE, written more than once in the program, is
// evaluated at its first occurrence in the frame; the others take its scalar
// and add the cycles that evaluation was charged (within a frame equal
// subtrees compute equal values and are charged equally; READ gives the
// register as the frame began). Found once a program, in begin().
//
// The memory is sized once (about 0.35 MB); the interpreter uses it only when
// given one (Interpreter::share_subtrees), and never while it tallies costs.
#include <cstdint>

#include "korevo/core/fixed.hpp"
#include "korevo/core/kernels.hpp"
#include "korevo/core/limits.hpp"
#include "korevo/core/program.hpp"

namespace korevo {

class SharedSubtrees {
 public:
  static constexpr int kMaxKept = 8;  // results kept a frame
  static constexpr int kUnused = -2;  // an input slot the operator does not have
  static constexpr int kNone = -1;    // no value number (not sharing)
  static constexpr int kImage = 0;    // IMAGE's value number

  // What identifies a matrix operation's result.
  struct Key {
    std::uint8_t sig = 0;
    std::int16_t in[2] = {kUnused, kUnused};  // the matrix inputs' value numbers
    Fixed param[4] = {0, 0, 0, 0};            // scalars, the window side, or the mask's canonical index
    bool operator==(const Key& o) const {
      return sig == o.sig && in[0] == o.in[0] && in[1] == o.in[1] && param[0] == o.param[0] && param[1] == o.param[1] &&
             param[2] == o.param[2] && param[3] == o.param[3];
    }
  };

  struct Kept {
    std::int16_t w = 0, h = 0;
    bool wide = false;  // charged as its wide entry (cost_profile.hpp)
    Elem data[kMaxPixels];
  };

  // Before each evaluation of `p`: forgets the last frame's values, and
  // reads p's masks again when p is not the program last seen (compared
  // node by node, so a reused Program buffer cannot be mistaken).
  void begin(const Program& p);

  // The value number of `key` in this frame (a new one if it is new).
  int value_number(const Key& key);
  // The kept result of value number vn, or null.
  const Kept* kept(int vn) const { return vn > kImage ? kept_of_[vn] : nullptr; }
  // Where a costly result numbered vn is to be computed when it will be
  // kept (a buffer free and vn not kept yet), so that keeping it copies
  // nothing; null when it will not be. The next call of keep(), before any
  // other reserve(), makes it vn's kept result.
  Elem* reserve(int vn);
  void keep(int vn, int w, int h, bool wide);

  // The mask index all masks with p.masks[m]'s coefficients share.
  int canonical_mask(int m) const { return canonical_mask_[m]; }

  std::uint64_t reuses() const { return reuses_; }  // operations served from a kept result, since construction
  void count_reuse() { ++reuses_; }

  // A repeated CoGH, CoGV or MMEAN subtree's evaluation in this frame.
  struct KeptScalar {
    std::uint32_t frame = 0;  // the frame it was kept in (begin() counts them)
    Fixed value = 0;
    std::int64_t cycles = 0;  // charged for evaluating it once
  };
  // The class of node i (the first node of a subtree written like it), or
  // kNone when node i is not a repeated CoGH, CoGV or MMEAN subtree.
  int scalar_class(int node) const { return scalar_class_[node]; }
  const KeptScalar* kept_scalar(int cls) const {
    return scalar_kept_[cls].frame == frame_ ? &scalar_kept_[cls] : nullptr;
  }
  void keep_scalar(int cls, Fixed value, std::int64_t cycles) { scalar_kept_[cls] = {frame_, value, cycles}; }
  // Scalar subtrees served from a kept evaluation, since construction.
  std::uint64_t scalar_reuses() const { return scalar_reuses_; }
  void count_scalar_reuse() { ++scalar_reuses_; }

 private:
  bool same_program(const Program& p) const;
  void find_repeated_scalars(const Program& p);

  bool seen_ = false;
  std::uint64_t reuses_ = 0, scalar_reuses_ = 0;
  std::uint32_t frame_ = 0;
  std::int16_t scalar_class_[kMaxNodes] = {};
  KeptScalar scalar_kept_[kMaxNodes];
  int keys_ = 1;  // value number 0 is IMAGE
  int kept_count_ = 0;
  Key key_[kMaxNodes + 1];
  Kept* kept_of_[kMaxNodes + 1] = {};
  std::int8_t canonical_mask_[kMaxMasks] = {};
  Program program_;  // the program last seen
  Kept buffers_[kMaxKept];
};

}  // namespace korevo
