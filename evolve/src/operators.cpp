#include "korevo/evolve/operators.hpp"

#include <algorithm>

namespace korevo::evolve {
namespace {

Type type_of(const Program& p, int i) { return p.signature(i).ret; }
bool is_leaf(const Program& p, int i) { return p.nodes[i].size == 1; }

// Picks uniformly one of the n candidates for which `ok(i)` holds among
// nodes [first, count): -1 if none. Two passes, no storage.
template <typename Ok>
int pick(Rng& rng, const Program& p, int first, Ok ok) {
  int n = 0;
  for (int i = first; i < p.count; ++i) n += ok(i) ? 1 : 0;
  if (n == 0) return -1;
  int k = static_cast<int>(rng.below(static_cast<std::uint32_t>(n)));
  for (int i = first; i < p.count; ++i)
    if (ok(i) && k-- == 0) return i;
  return -1;
}

// Koza's rule: an internal point with probability `internal_share` when
// there is one among the candidates, else a leaf.
template <typename Ok>
int pick_point(Rng& rng, const Program& p, double internal_share, Ok ok) {
  const bool want_internal = rng.chance(internal_share);
  const int preferred = pick(rng, p, 1, [&](int i) { return ok(i) && is_leaf(p, i) != want_internal; });
  if (preferred >= 0) return preferred;
  return pick(rng, p, 1, ok);
}

// The nodes an operator may pick: all but the root, or with branch_first one
// of ROOT's two branches. `which` names it (0 omega, 1 V) so that crossover
// can take the same branch of its second parent.
struct Span {
  int first, end;
  bool has(int i) const { return i >= first && i < end; }
};
Span whole(const Program& p) { return {1, p.count}; }
Span branch(const Program& p, int which) {
  const int omega_end = 1 + p.nodes[1].size;
  return which == 0 ? Span{1, omega_end} : Span{omega_end, p.count};
}
int draw_branch(Rng& rng, const OperatorConfig& cfg) { return cfg.branch_first ? static_cast<int>(rng.below(2)) : -1; }
Span span_of(const Program& p, int which) { return which < 0 ? whole(p) : branch(p, which); }

}  // namespace

void tree_facts(const Program& p, TreeFacts& out) {
  out.depth[0] = 1;
  out.parent[0] = -1;
  for (int i = 0; i < p.count; ++i) {  // prefix order: a parent comes before its children
    int c = i + 1;
    for (int k = 0; k < p.signature(i).arity; ++k) {
      out.depth[c] = static_cast<std::uint8_t>(out.depth[i] + 1);
      out.parent[c] = static_cast<std::int16_t>(i);
      c += p.nodes[c].size;
    }
  }
  for (int i = p.count - 1; i >= 0; --i) {  // children come after their parent
    int h = 0, c = i + 1;
    for (int k = 0; k < p.signature(i).arity; ++k) {
      h = std::max<int>(h, out.height[c]);
      c += p.nodes[c].size;
    }
    out.height[i] = static_cast<std::uint8_t>(h + 1);
  }
}

bool splice(const Program& a, int i, const Program& b, int j, Program& out) {
  const int removed = a.nodes[i].size, inserted = b.nodes[j].size;
  const int count = a.count - removed + inserted;
  if (count > kMaxNodes) return false;
  Program r;
  r.count = static_cast<std::uint16_t>(count);
  // Masks are renumbered in the order their nodes appear.
  auto copy_node = [&](const Program& from, int k, int at) -> bool {
    Node n = from.nodes[k];
    if (from.op(k) == Op::MaskConstant) {
      if (r.mask_count >= kMaxMasks) return false;
      r.masks[r.mask_count] = from.masks[n.value];
      n.value = r.mask_count++;
    }
    r.nodes[at] = n;
    return true;
  };
  int at = 0;
  for (int k = 0; k < i; ++k)
    if (!copy_node(a, k, at++)) return false;
  for (int k = j; k < j + inserted; ++k)
    if (!copy_node(b, k, at++)) return false;
  for (int k = i + removed; k < a.count; ++k)
    if (!copy_node(a, k, at++)) return false;
  // The ancestors of i grow or shrink by the difference.
  for (int k = 0; k < i; ++k)
    if (k + a.nodes[k].size > i) r.nodes[k].size = static_cast<std::uint16_t>(r.nodes[k].size - removed + inserted);
  out = r;
  return true;
}

bool within_limits(const Program& p, const OperatorConfig& cfg) {
  ProgramShape shape;
  return check_program(p, &shape).ok && shape.depth <= cfg.max_depth;
}

bool crossover(Rng& rng, const OperatorConfig& cfg, const Program& a, const Program& b, Program& child_a,
               Program& child_b) {
  static thread_local TreeFacts fa, fb;
  tree_facts(a, fa);
  tree_facts(b, fb);
  // A point of a that has at least one partner in b.
  auto fits = [&](int i, int j) {
    return type_of(a, i) == type_of(b, j) && fa.depth[i] + fb.height[j] - 1 <= cfg.max_depth &&
           fb.depth[j] + fa.height[i] - 1 <= cfg.max_depth &&
           a.count - a.nodes[i].size + b.nodes[j].size <= kMaxNodes &&
           b.count - b.nodes[j].size + a.nodes[i].size <= kMaxNodes;
  };
  const int which = draw_branch(rng, cfg);
  const Span sa = span_of(a, which), sb = span_of(b, which);
  const int i = pick_point(rng, a, cfg.internal_point_share, [&](int ii) {
    if (!sa.has(ii)) return false;
    for (int j = sb.first; j < sb.end; ++j)
      if (fits(ii, j)) return true;
    return false;
  });
  if (i < 0) return false;
  const int j = pick_point(rng, b, cfg.internal_point_share, [&](int jj) { return sb.has(jj) && fits(i, jj); });
  if (j < 0) return false;
  return splice(a, i, b, j, child_a) && splice(b, j, a, i, child_b);
}

bool standard_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out) {
  static thread_local TreeFacts f;
  static thread_local Program fresh;
  tree_facts(p, f);
  const Span span = span_of(p, draw_branch(rng, cfg));
  const int i = pick(rng, p, 1, [&](int k) { return span.has(k) && f.depth[k] <= cfg.max_depth; });
  if (i < 0) return false;
  const int depth = std::min(cfg.mutation_max_depth, cfg.max_depth - f.depth[i] + 1);
  fresh.count = 0;
  fresh.mask_count = 0;
  if (!grow_subtree(rng, cfg.generator, type_of(p, i), depth, false, fresh)) return false;
  return splice(p, i, fresh, 0, out);
}

bool shrink_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out) {
  const Span span = span_of(p, draw_branch(rng, cfg));
  auto same_type_children = [&](int i, int* children) {
    int n = 0, c = i + 1;
    for (int k = 0; k < p.signature(i).arity; ++k, c += p.nodes[c].size)
      if (type_of(p, c) == type_of(p, i)) children[n++] = c;
    return n;
  };
  int children[kMaxArity];
  const int i =
      pick(rng, p, 1, [&](int k) { return span.has(k) && !is_leaf(p, k) && same_type_children(k, children) > 0; });
  if (i < 0) return false;
  const int n = same_type_children(i, children);
  return splice(p, i, p, children[rng.below(static_cast<std::uint32_t>(n))], out);
}

namespace {
// Nodes whose value is part of their meaning (a constant, a mask, a register):
// swapping their operator would misread it.
bool carries_value(Op op) { return op == Op::Constant || op == Op::MaskConstant || has_register(op); }

// The other signatures with the same result and argument types as `sig`.
int alternatives(int sig, int* out) {
  const Signature& s = kSignatures[sig];
  int n = 0;
  if (carries_value(s.op)) return 0;
  for (int t = 0; t < kSignatureCount; ++t) {
    const Signature& o = kSignatures[t];
    if (o.op != s.op && o.op != Op::ROOT && !carries_value(o.op) && o.ret == s.ret && o.arity == s.arity &&
        std::equal(s.args, s.args + s.arity, o.args))
      out[n++] = t;
  }
  return n;
}
}  // namespace

bool swap_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out) {
  int options[kSignatureCount];
  const Span span = span_of(p, draw_branch(rng, cfg));
  const int i = pick(rng, p, 1, [&](int k) { return span.has(k) && alternatives(p.nodes[k].sig, options) > 0; });
  if (i < 0) return false;
  const int n = alternatives(p.nodes[i].sig, options);
  out = p;
  out.nodes[i].sig = static_cast<std::uint8_t>(options[rng.below(static_cast<std::uint32_t>(n))]);
  return true;
}

bool ephemeral_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out) {
  const Span span = span_of(p, draw_branch(rng, cfg));
  const int i = pick(rng, p, 1, [&](int k) { return span.has(k) && carries_value(p.op(k)); });
  if (i < 0) return false;
  out = p;
  if (p.op(i) == Op::Constant)
    out.nodes[i].value = random_constant(rng, cfg.generator);
  else if (p.op(i) == Op::MaskConstant)
    random_mask(rng, out.masks[out.nodes[i].value]);
  else
    out.nodes[i].value = random_register(rng, cfg.generator);  // another register
  return true;
}

}  // namespace korevo::evolve
