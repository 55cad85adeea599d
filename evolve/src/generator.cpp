#include "korevo/evolve/generator.hpp"

#include <algorithm>
#include <cmath>

namespace korevo::evolve {
namespace {

// Operators (not signatures) that can return `t`: each primitive has the same
// chance, whatever its number of signatures, as in the paper's primitive set.
struct Choices {
  Op ops[kOpCount + 2];
  int count = 0;
};

constexpr bool returns(Op op, Type t) {
  for (const Signature& s : kSignatures)
    if (s.op == op && s.ret == t) return true;
  return false;
}

constexpr bool is_terminal(Op op) { return kSignatures[first_signature(op)].arity == 0; }

// `registers`: READ and WRITE; `last`: LASTOMEGA and LASTV. With the last
// outputs, a constant is listed twice among the terminals, so that constants
// stay half of the scalar leaves and the two last outputs a quarter each
// (gains and thresholds are what most leaves need to be); with the registers
// on as well, READ takes a fifth and constants two.
constexpr Choices make_choices(Type t, bool terminals, bool functions, bool registers, bool last) {
  Choices c;
  for (int k = 0; k < kOpCount; ++k) {
    const Op op = static_cast<Op>(k);
    if (op == Op::ROOT || !returns(op, t)) continue;
    if (has_register(op) && !registers) continue;
    if ((op == Op::LASTOMEGA || op == Op::LASTV) && !last) continue;
    const bool terminal = is_terminal(op);
    if ((terminal && terminals) || (!terminal && functions)) c.ops[c.count++] = op;
    if (terminal && terminals && op == Op::Constant && last) c.ops[c.count++] = op;
  }
  return c;
}

// The primitive set by result type; kChoices[registers][last] adds the state
// primitives that are on.
struct ChoiceSet {
  Choices functions[3], any[3], terminals[3];
};
constexpr ChoiceSet make_choice_set(bool registers, bool last) {
  ChoiceSet s;
  for (int t = 0; t < 3; ++t) {
    s.functions[t] = make_choices(static_cast<Type>(t), false, true, registers, last);
    s.any[t] = make_choices(static_cast<Type>(t), true, true, registers, last);
    s.terminals[t] = make_choices(static_cast<Type>(t), true, false, registers, last);
  }
  return s;
}
const ChoiceSet kChoices[2][2] = {{make_choice_set(false, false), make_choice_set(false, true)},
                                  {make_choice_set(true, false), make_choice_set(true, true)}};

int pick_signature(Rng& rng, Op op, Type t) {
  int candidates[8], n = 0;
  for (int s = 0; s < kSignatureCount; ++s)
    if (kSignatures[s].op == op && kSignatures[s].ret == t) candidates[n++] = s;
  return candidates[rng.below(static_cast<std::uint32_t>(n))];
}

bool grow(Rng& rng, const GeneratorConfig& cfg, Type type, int depth, bool full, Program& p) {
  const int ti = static_cast<int>(type);
  const ChoiceSet& set = kChoices[cfg.state_registers > 0 ? 1 : 0][cfg.last_outputs ? 1 : 0];
  const Choices& from =
      depth <= 1 ? set.terminals[ti] : (full && set.functions[ti].count > 0 ? set.functions[ti] : set.any[ti]);
  const Op op = from.ops[rng.below(static_cast<std::uint32_t>(from.count))];
  if (p.count >= kMaxNodes) return false;
  const int i = p.count++;
  const int sig = pick_signature(rng, op, type);
  p.nodes[i] = Node{static_cast<std::uint8_t>(sig), 0, 1, 0};
  if (op == Op::Constant) {
    p.nodes[i].value = random_constant(rng, cfg);
  } else if (op == Op::MaskConstant) {
    if (p.mask_count >= kMaxMasks) return false;
    random_mask(rng, p.masks[p.mask_count]);
    p.nodes[i].value = p.mask_count++;
  } else if (has_register(op)) {
    p.nodes[i].value = random_register(rng, cfg);
  }
  const Signature& s = kSignatures[sig];
  for (int k = 0; k < s.arity; ++k)
    if (!grow(rng, cfg, s.args[k], depth - 1, full, p)) return false;
  p.nodes[i].size = static_cast<std::uint16_t>(p.count - i);
  return true;
}

}  // namespace

Fixed random_constant(Rng& rng, const GeneratorConfig& cfg) {
  if (cfg.gain_share > 0 && rng.chance(cfg.gain_share)) {
    const double lo = std::log10(cfg.gain_min), hi = std::log10(cfg.gain_max);
    const double gain = std::pow(10.0, lo + (hi - lo) * rng.unit());
    return static_cast<Fixed>(std::lround((rng.chance(0.5) ? gain : -gain) * 65536.0));
  }
  if (rng.chance(cfg.unit_constant_share)) return static_cast<Fixed>(rng.between(-kOne, kOne));
  return fixed_from_int(static_cast<std::int32_t>(rng.between(0, 255)));
}

std::int32_t random_register(Rng& rng, const GeneratorConfig& cfg) {
  return static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(std::max(cfg.state_registers, 1))));
}

void random_mask(Rng& rng, Mask& out) {
  out = Mask{};
  out.side = static_cast<std::uint8_t>(3 + 2 * rng.below(3));
  for (int k = 0; k < out.side * out.side; ++k)
    out.coef[k] = static_cast<std::int8_t>(rng.between(kMaskCoefMin, kMaskCoefMax));
}

bool grow_subtree(Rng& rng, const GeneratorConfig& cfg, Type type, int depth, bool full, Program& p) {
  const std::uint16_t count = p.count;
  const std::uint8_t masks = p.mask_count;
  if (depth >= 1 && grow(rng, cfg, type, depth, full, p)) return true;
  p.count = count;
  p.mask_count = masks;
  return false;
}

bool random_program(Rng& rng, const GeneratorConfig& cfg, int depth, bool full, Program& out) {
  if (depth < 2) depth = 2;
  if (depth > kMaxDepth) depth = kMaxDepth;
  for (int attempt = 0; attempt < 64; ++attempt) {
    // Deep full trees outgrow the node limit (five-argument EXTRACT): after
    // half the tries, grow instead.
    if (attempt == 32) full = false;
    // Still too big: grow shallower (the depth is a maximum for grow).
    if (attempt >= 48 && depth > 2) --depth;
    out.count = 1;
    out.mask_count = 0;
    out.nodes[0] = Node{static_cast<std::uint8_t>(first_signature(Op::ROOT)), 0, 1, 0};
    if (!grow_subtree(rng, cfg, Type::Scalar, depth - 1, full, out)) continue;
    if (!grow_subtree(rng, cfg, Type::Scalar, depth - 1, full, out)) continue;
    out.nodes[0].size = out.count;
    if (check_program(out).ok) return true;
  }
  return false;
}

bool ramped_program(Rng& rng, const GeneratorConfig& cfg, Program& out) {
  const int depth = static_cast<int>(rng.between(cfg.min_depth, cfg.max_depth));
  const bool full = rng.chance(0.5);
  return random_program(rng, cfg, depth, full, out);
}

}  // namespace korevo::evolve
