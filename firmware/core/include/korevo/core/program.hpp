#pragma once
// A program: a flat prefix-order array of plain nodes of fixed capacity, with its
// CONV masks in a small constant pool. No pointers, no heap: a Program can be
// copied with memcpy and sent over a network as it is.
#include <cstdint>

#include "korevo/core/limits.hpp"
#include "korevo/core/primitives.hpp"

namespace korevo {

struct Node {
  std::uint8_t sig;  // index into kSignatures (operator and types)
  std::uint8_t unused = 0;
  std::uint16_t size;  // nodes in the subtree rooted here, itself included
  std::int32_t value;  // Constant: Q16.16 value; MaskConstant: index into masks
};
static_assert(sizeof(Node) == 8);

struct Mask {
  std::uint8_t side;                              // 3, 5 or 7
  std::int8_t coef[kMaxMaskSide * kMaxMaskSide];  // row-major, c / 16
};

struct Program {
  std::uint16_t count = 0;
  std::uint8_t mask_count = 0;
  Node nodes[kMaxNodes];
  Mask masks[kMaxMasks];

  const Signature& signature(int i) const { return kSignatures[nodes[i].sig]; }
  Op op(int i) const { return kSignatures[nodes[i].sig].op; }
};

// Why a program is not runnable, with the node it concerns (-1 for the whole).
struct ProgramCheck {
  bool ok = true;
  int node = -1;
  const char* reason = "";
};

// Facts computed by a check, used by the loader, the generator and the evolver.
struct ProgramShape {
  int depth = 0;         // tree depth, a single node = 1
  int matrix_slots = 0;  // matrix temporaries the interpreter will hold at once
};

// Structural and type check of a whole program against the interpreter's limits:
// subtree sizes consistent, every argument of the right type, ROOT at the top
// and nowhere else, constants in range, depth, node and slot limits respected.
ProgramCheck check_program(const Program& p, ProgramShape* shape = nullptr);

// Signature index of (op, return type, argument types), or -1 if none matches.
int find_signature(Op op, const Type* args, int arity);

// True when some node of p is IMAGE: a program without one computes the same
// whatever the camera shows.
bool reads_image(const Program& p);

// True when some node of p is READ or WRITE: its outputs depend on the frames
// before, and it needs program format 2.
bool uses_state(const Program& p);

// Index of the k-th child (k from 0) of node i.
inline int child_index(const Program& p, int i, int k) {
  int c = i + 1;
  for (int j = 0; j < k; ++j) c += p.nodes[c].size;
  return c;
}

}  // namespace korevo
