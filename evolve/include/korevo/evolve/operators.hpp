#pragma once
// The variation operators, with Open BEAGLE's meaning, on the interpreter's
// flat prefix programs. Each one chooses its points only among candidates
// whose result fits the depth and node limits, so it never builds a tree it
// must throw away for those; the one limit it cannot see ahead, the matrix
// temporaries a program holds at once, is checked after (check_program), and
// an offspring that breaks it is refused like any failed operation: the
// caller passes the parent on unchanged.
#include <cstdint>

#include "korevo/core/program.hpp"
#include "korevo/core/random.hpp"
#include "korevo/evolve/generator.hpp"

namespace korevo::evolve {

struct OperatorConfig {
  int max_depth = kMaxDepth;          // tree depth limit (a single node has depth 1)
  double internal_point_share = 0.9;  // crossover: a point is internal with this probability (Koza's 90/10)
  int mutation_max_depth = 5;         // standard mutation: new subtrees at most this deep
  // Every operator first picks ROOT's omega or V branch (even odds), then its
  // point inside it; crossover swaps omega with omega, V with V. Off (the
  // paper): points are drawn over the whole tree, where the omega branch is
  // often one leaf against a V branch of dozens of nodes.
  bool branch_first = false;
  GeneratorConfig generator;  // for the subtrees and constants that mutations draw
};

// Per-node facts of a program, in one pass: depth (root = 1), height of the
// subtree (leaf = 1) and the parent (-1 for the root).
struct TreeFacts {
  std::uint8_t depth[kMaxNodes];
  std::uint8_t height[kMaxNodes];
  std::int16_t parent[kMaxNodes];
};
void tree_facts(const Program& p, TreeFacts& out);

// out = a with the subtree at node i replaced by b's subtree at node j (masks
// carried along). False if the result exceeds the node or mask capacity.
bool splice(const Program& a, int i, const Program& b, int j, Program& out);

// Subtree crossover between a and b at type-compatible points: both
// offspring. False, leaving them undefined, when no pair of points fits.
bool crossover(Rng& rng, const OperatorConfig& cfg, const Program& a, const Program& b, Program& child_a,
               Program& child_b);
// Replaces a random subtree with a newly grown one of its type.
bool standard_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out);
// Replaces a node that has a child of its own type with that child.
bool shrink_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out);
// Replaces one node's primitive with another of the same argument and
// result types (ADD for SUB, MEAN for MEDIAN...). In this primitive set only
// functions have such alternatives, so only functions are swapped.
bool swap_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out);
// Redraws one ephemeral constant (a scalar or a CONV mask) or a state primitive's register.
bool ephemeral_mutation(Rng& rng, const OperatorConfig& cfg, const Program& p, Program& out);

// True when p passes check_program and is within cfg's depth limit.
bool within_limits(const Program& p, const OperatorConfig& cfg);

}  // namespace korevo::evolve
