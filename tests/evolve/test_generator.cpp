// The typed random generator: every program is well typed and within the
// limits, ramped half-and-half reaches the depths it should, every operator
// appears, and printing then parsing gives the program back.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <set>

#include "korevo/core/program_text.hpp"
#include "korevo/evolve/generator.hpp"

namespace korevo::evolve {
namespace {

// Every primitive and signature drawn (the state primitives only when on:
// READ and WRITE with registers, LASTOMEGA and LASTV with the last outputs),
// every program well typed, within the limits, and read back as written.
bool is_on(Op op, int state_registers, bool last_outputs) {
  if (has_register(op)) return state_registers > 0;
  if (is_state_op(op)) return last_outputs;
  return true;
}

void expect_whole_primitive_set(int state_registers, bool last_outputs = false) {
  Rng rng(42);
  GeneratorConfig cfg;
  cfg.state_registers = state_registers;
  cfg.last_outputs = last_outputs;
  auto p = std::make_unique<Program>();
  auto back = std::make_unique<Program>();
  int op_seen[kOpCount] = {};
  int sig_seen[kSignatureCount] = {};
  int depth_seen[kMaxDepth + 1] = {};
  for (int i = 0; i < 5000; ++i) {
    ASSERT_TRUE(ramped_program(rng, cfg, *p));
    ProgramShape shape;
    const ProgramCheck check = check_program(*p, &shape);
    ASSERT_TRUE(check.ok) << check.reason;
    ASSERT_GE(shape.depth, 2);
    ASSERT_LE(shape.depth, cfg.max_depth);
    ++depth_seen[shape.depth];
    for (int n = 0; n < p->count; ++n) {
      ++op_seen[static_cast<int>(p->op(n))];
      ++sig_seen[p->nodes[n].sig];
    }
    Error err;
    const std::string text = format_expression(*p);
    ASSERT_TRUE(parse_expression(text, *back, err)) << text << ": " << err.to_string();
    ASSERT_EQ(format_expression(*back), text);
    ASSERT_EQ(back->count, p->count);
  }
  for (int k = 0; k < kOpCount; ++k) {
    if (!is_on(static_cast<Op>(k), state_registers, last_outputs))
      EXPECT_EQ(op_seen[k], 0) << op_name(static_cast<Op>(k));
    else
      EXPECT_GT(op_seen[k], 0) << op_name(static_cast<Op>(k));
  }
  for (int s = 0; s < kSignatureCount; ++s)
    if (is_on(kSignatures[s].op, state_registers, last_outputs)) {
      EXPECT_GT(sig_seen[s], 0) << "signature " << s;
    }
  for (int d = 2; d <= cfg.max_depth; ++d) EXPECT_GT(depth_seen[d], 0) << "depth " << d;
}

TEST(Generator, ProgramsAreWellTypedWithinLimitsAndRoundTrip) { expect_whole_primitive_set(0); }
TEST(Generator, StatePrimitivesAreDrawnWhenOn) { expect_whole_primitive_set(kStateRegisters); }
TEST(Generator, LastOutputsAreDrawnWhenOn) { expect_whole_primitive_set(0, true); }
TEST(Generator, EveryStatePrimitiveTogether) { expect_whole_primitive_set(2, true); }

// With the last outputs on, constants stay half of the scalar leaves, and
// LASTOMEGA and LASTV a quarter each.
TEST(Generator, LastOutputsTakeAQuarterOfTheScalarLeavesEach) {
  Rng rng(7);
  GeneratorConfig cfg;
  cfg.last_outputs = true;
  auto p = std::make_unique<Program>();
  int constants = 0, last_omega = 0, last_v = 0;
  for (int i = 0; i < 3000; ++i) {
    ASSERT_TRUE(ramped_program(rng, cfg, *p));
    for (int n = 0; n < p->count; ++n) {
      constants += p->op(n) == Op::Constant;
      last_omega += p->op(n) == Op::LASTOMEGA;
      last_v += p->op(n) == Op::LASTV;
    }
  }
  const double leaves = constants + last_omega + last_v;
  EXPECT_NEAR(constants / leaves, 0.5, 0.03);
  EXPECT_NEAR(last_omega / leaves, 0.25, 0.03);
  EXPECT_NEAR(last_v / leaves, 0.25, 0.03);
}

TEST(Generator, StatePrimitivesUseOnlyTheRegistersAllowed) {
  Rng rng(3);
  GeneratorConfig cfg;
  cfg.state_registers = 2;
  auto p = std::make_unique<Program>();
  int used[kStateRegisters] = {};
  for (int i = 0; i < 2000; ++i) {
    ASSERT_TRUE(ramped_program(rng, cfg, *p));
    for (int n = 0; n < p->count; ++n)
      if (is_state_op(p->op(n))) ++used[p->nodes[n].value];
  }
  EXPECT_GT(used[0], 0);
  EXPECT_GT(used[1], 0);
  EXPECT_EQ(used[2] + used[3], 0);
}

TEST(Generator, FullTreesReachTheirDepthOnEveryBranch) {
  Rng rng(7);
  GeneratorConfig cfg;
  auto p = std::make_unique<Program>();
  for (int i = 0; i < 500; ++i) {
    const int depth = 2 + i % 4;
    ASSERT_TRUE(random_program(rng, cfg, depth, true, *p));
    ProgramShape shape;
    ASSERT_TRUE(check_program(*p, &shape).ok);
    EXPECT_EQ(shape.depth, depth);
    // Every leaf of a full tree sits at the maximum depth, except below
    // operators whose arguments have no functions of their type (masks).
    std::function<void(int, int)> walk = [&](int n, int level) {
      const Signature& s = p->signature(n);
      if (s.arity == 0) {
        if (s.op != Op::MaskConstant) {
          EXPECT_EQ(level, depth) << format_expression(*p);
        }
        return;
      }
      for (int k = 0, c = n + 1; k < s.arity; ++k, c += p->nodes[c].size) walk(c, level + 1);
    };
    walk(0, 1);
  }
}

TEST(Generator, TheSameSeedGivesTheSamePrograms) {
  GeneratorConfig cfg;
  Rng a(99), b(99), c(100);
  auto pa = std::make_unique<Program>(), pb = std::make_unique<Program>(), pc = std::make_unique<Program>();
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(ramped_program(a, cfg, *pa));
    ASSERT_TRUE(ramped_program(b, cfg, *pb));
    ASSERT_TRUE(ramped_program(c, cfg, *pc));
    ASSERT_EQ(format_expression(*pa), format_expression(*pb));
    differ += format_expression(*pa) != format_expression(*pc);
  }
  EXPECT_GT(differ, 150);
}

TEST(Generator, RandomDrawsAreUniformAndPlatformIndependent) {
  Rng r(1);
  // The stream is fixed by the algorithm (SplitMix64 seeding, xoshiro256**,
  // Lemire's bounded draw): these values must hold on every platform.
  EXPECT_EQ(r.next(), 0xb3f2af6d0fc710c5ull);
  EXPECT_EQ(r.next(), 0x853b559647364ceaull);
  Rng bounded(7);
  EXPECT_EQ(bounded.below(1000), 700u);
  EXPECT_EQ(bounded.below(1000), 278u);
  int counts[7] = {};
  for (int i = 0; i < 70000; ++i) ++counts[r.below(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  const Rng d1 = Rng::derive(5, 1, 2, 3), d2 = Rng::derive(5, 1, 2, 4);
  EXPECT_NE(Rng(d1).next(), Rng(d2).next());
}

}  // namespace
}  // namespace korevo::evolve
