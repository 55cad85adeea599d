#pragma once
// Typed random programs: Koza's full and grow methods over the primitive set,
// and ramped half-and-half (Open BEAGLE's initialisation), within the
// interpreter's limits.
#include <cstdint>

#include "korevo/core/fixed.hpp"
#include "korevo/core/program.hpp"
#include "korevo/core/random.hpp"

namespace korevo::evolve {

struct GeneratorConfig {
  int min_depth = 2;  // ramped half-and-half: depth drawn in [min_depth, max_depth]
  int max_depth = 5;
  double unit_constant_share = 0.5;  // ephemeral scalars: share drawn in [-1, 1]; the rest are gray levels 0..255
  // Of the ephemeral scalars, this share first (before the two kinds above)
  // is a gain: a random sign times 10^u, u uniform in [log10 gain_min,
  // log10 gain_max], so that 0.05 and 5 are as likely as 0.5 (a steering
  // gain of -4 is out of reach of [-1, 1]). 0: off (the paper).
  double gain_share = 0.0;
  double gain_min = 0.01, gain_max = 30.0;
  // The state primitives (READ k, WRITE k x) on registers 0 .. state_registers
  // - 1, drawn like any other primitive; 0 leaves them out (the paper).
  int state_registers = 0;
  // The state terminals LASTOMEGA and LASTV (the program's own outputs of the
  // frame before), a quarter of the scalar leaves each (a fifth with the
  // registers on); false leaves them out (the paper).
  bool last_outputs = false;
};

// Appends a random subtree of type `type` to p (prefix order), at most `depth`
// levels deep; `full` grows every branch to that depth. Returns false, leaving
// p.count and p.mask_count as they were, if the node or mask capacity runs out.
bool grow_subtree(Rng& rng, const GeneratorConfig& cfg, Type type, int depth, bool full, Program& p);

// A whole random program (ROOT and two scalar subtrees) of the given depth,
// by full or grow, that passes check_program. Retries draws that exceed the
// limits, switching from full to grow after 32 tries (deep full trees exceed
// the node limit) and lowering the depth after 48; false only if none of 64
// tries fits.
bool random_program(Rng& rng, const GeneratorConfig& cfg, int depth, bool full, Program& out);

// Ramped half-and-half: depth uniform in [min_depth, max_depth], full or grow
// with even odds.
bool ramped_program(Rng& rng, const GeneratorConfig& cfg, Program& out);

// A random ephemeral scalar, a random CONV mask, a random state register.
Fixed random_constant(Rng& rng, const GeneratorConfig& cfg);
void random_mask(Rng& rng, Mask& out);
std::int32_t random_register(Rng& rng, const GeneratorConfig& cfg);

}  // namespace korevo::evolve
