#include "korevo/core/program.hpp"

#include <cstdio>

#include "korevo/core/cost_profile.hpp"

namespace korevo {
namespace {

struct Walk {
  const Program& p;
  ProgramCheck result;

  bool fail(int node, const char* reason) {
    if (result.ok) result = {false, node, reason};
    return false;
  }

  // Checks the subtree at i (reached at `level`, the root at 1), and reports its
  // depth and the matrix slots its evaluation holds at once. The recursion stops
  // one level past kMaxDepth, so stack use is bounded whatever the input.
  bool subtree(int i, int level, Type expected, int& depth, int& slots) {
    if (level > kMaxDepth) return fail(i, "tree deeper than the depth limit");
    if (i >= p.count) return fail(i, "subtree runs past the end of the program");
    const Node& n = p.nodes[i];
    if (n.sig >= kSignatureCount) return fail(i, "unknown operator code");
    const Signature& sig = kSignatures[n.sig];
    if (sig.op == Op::ROOT) return fail(i, "ROOT below the top of the tree");
    if (sig.ret != expected) return fail(i, "argument of the wrong type");
    if (n.size < 1 || i + n.size > p.count) return fail(i, "subtree size out of range");
    if (sig.op == Op::MaskConstant) {
      if (n.value < 0 || n.value >= p.mask_count) return fail(i, "mask index out of range");
      const Mask& m = p.masks[n.value];
      if (m.side != 3 && m.side != 5 && m.side != 7) return fail(i, "mask side not 3, 5 or 7");
      for (int k = 0; k < m.side * m.side; ++k)
        if (m.coef[k] < kMaskCoefMin || m.coef[k] > kMaskCoefMax) return fail(i, "mask coefficient out of range");
    }
    if (has_register(sig.op) && (n.value < 0 || n.value >= kStateRegisters))
      return fail(i, "state register out of range");
    int c = i + 1, held = 0, peak = 0, max_depth = 0;
    int child_slots[kMaxArity] = {};
    for (int k = 0; k < sig.arity; ++k) {
      int d = 0, s = 0;
      if (!subtree(c, level + 1, sig.args[k], d, s)) return false;
      child_slots[k] = s;
      if (d > max_depth) max_depth = d;
      if (held + s > peak) peak = held + s;
      // A computed matrix holds a slot; IMAGE is the interpreter's own buffer.
      if (sig.args[k] == Type::Matrix && kSignatures[p.nodes[c].sig].op != Op::IMAGE) ++held;
      c += p.nodes[c].size;
    }
    if (c != i + n.size) return fail(i, "subtree size does not match its children");
    if (sig.op == Op::IfThenElse) {
      // Only one branch runs, and the chosen value passes up without a copy.
      peak = child_slots[0] > child_slots[1] ? child_slots[0] : child_slots[1];
      if (child_slots[2] > peak) peak = child_slots[2];
      if (child_slots[3] > peak) peak = child_slots[3];
    } else if (sig.ret == Type::Matrix && sig.op != Op::IMAGE && held + 1 > peak) {
      peak = held + 1;  // the output, while the arguments are still held
    }
    depth = max_depth + 1;
    slots = peak;
    return true;
  }
};

}  // namespace

ProgramCheck check_program(const Program& p, ProgramShape* shape) {
  Walk w{p, {}};
  if (p.count < 3) return {false, -1, "program too short: ROOT needs two scalar arguments"};
  if (p.count > kMaxNodes) return {false, -1, "more nodes than the interpreter holds"};
  if (p.mask_count > kMaxMasks) return {false, -1, "more masks than the interpreter holds"};
  if (p.nodes[0].sig >= kSignatureCount || kSignatures[p.nodes[0].sig].op != Op::ROOT)
    return {false, 0, "the program does not start with ROOT"};
  if (p.nodes[0].size != p.count) return {false, 0, "ROOT does not span the whole program"};
  int depth0 = 0, depth1 = 0, slots0 = 0, slots1 = 0;
  const int c1 = 1;
  if (!w.subtree(c1, 2, Type::Scalar, depth0, slots0)) return w.result;
  const int c2 = c1 + p.nodes[c1].size;
  if (!w.subtree(c2, 2, Type::Scalar, depth1, slots1)) return w.result;
  if (c2 + p.nodes[c2].size != p.count) return {false, 0, "ROOT does not span the whole program"};
  const int slots = slots0 > slots1 ? slots0 : slots1;
  if (slots > kMatrixSlots) return {false, 0, "needs more matrix temporaries than the interpreter holds"};
  if (shape) {
    shape->depth = 1 + (depth0 > depth1 ? depth0 : depth1);
    shape->matrix_slots = slots;
  }
  return {};
}

bool reads_image(const Program& p) {
  for (int i = 0; i < p.count; ++i)
    if (p.op(i) == Op::IMAGE) return true;
  return false;
}

bool uses_state(const Program& p) {
  for (int i = 0; i < p.count; ++i)
    if (is_state_op(p.op(i))) return true;
  return false;
}

int find_signature(Op op, const Type* args, int arity) {
  for (int s = 0; s < kSignatureCount; ++s) {
    const Signature& sig = kSignatures[s];
    if (sig.op != op || sig.arity != arity) continue;
    bool match = true;
    for (int k = 0; k < arity; ++k) match = match && sig.args[k] == args[k];
    if (match) return s;
  }
  return -1;
}

void cost_entry_name(int entry, char* out) {
  for (int s = 0; s < kSignatureCount; ++s) {
    const Signature& sig = kSignatures[s];
    const int first = kCostEntries.first[s];
    const int n = cost_entries_of(sig.op);
    if (entry < first || entry >= first + n) continue;
    if (is_windowed(sig.op)) {
      const int k = entry - first;
      if (k < 3)
        std::snprintf(out, 24, "%s.%d", op_name(sig.op), 3 + 2 * k);
      else  // the wide entries (cost_profile.hpp)
        std::snprintf(out, 24, "%s.%d.wide", op_name(sig.op), first_wide_side(sig.op) + 2 * (k - 3));
    } else if (sig.op == Op::ADD || sig.op == Op::SUB || sig.op == Op::MUL || sig.op == Op::DIV ||
               sig.op == Op::IfThenElse) {
      // Letters of the arguments that tell the signatures apart.
      char letters[8] = {};
      int k0 = sig.op == Op::IfThenElse ? 2 : 0, len = 0;
      for (int k = k0; k < sig.arity && len < 2; ++k) {
        letters[len++] = sig.args[k] == Type::Matrix ? 'M' : 'S';
        if (sig.op == Op::IfThenElse) break;
      }
      std::snprintf(out, 24, "%s.%s", op_name(sig.op), letters);
    } else if (sig.op == Op::Constant) {
      std::snprintf(out, 24, "CONST");
    } else if (sig.op == Op::MaskConstant) {
      std::snprintf(out, 24, "MASK");
    } else {
      std::snprintf(out, 24, "%s", op_name(sig.op));
    }
    return;
  }
  std::snprintf(out, 24, "?");
}

}  // namespace korevo
