// Shared subtrees (a desktop lever): a matrix operation equal in value to one
// already computed in the frame is reused, and the results and cycles are
// those of computing every occurrence, on every signature, across
// IfThenElse branches and when the program changes.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/shared_subtrees.hpp"
#include "test_support.hpp"

namespace korevo {
namespace {

using test::program;

struct Pair {
  std::unique_ptr<Interpreter> plain = std::make_unique<Interpreter>(test::counting_profile());
  std::unique_ptr<Interpreter> sharing = std::make_unique<Interpreter>(test::counting_profile());
  std::unique_ptr<SharedSubtrees> shared = std::make_unique<SharedSubtrees>();
  Pair() { sharing->share_subtrees(shared.get()); }

  // Both on the same frames: every output and the cycles equal.
  void expect_same(const Program& p, const std::string& what, int frames = 3) {
    test::TestRng rng(11);
    for (int f = 0; f < frames; ++f) {
      const std::vector<std::uint8_t> img = test::line_image(rng, 160, 120);
      ASSERT_TRUE(plain->set_image(img.data(), 160, 120, 160));
      ASSERT_TRUE(sharing->set_image(img.data(), 160, 120, 160));
      const EvalResult a = plain->run(p);
      const EvalResult b = sharing->run(p);
      EXPECT_EQ(a.ok, b.ok) << what;
      EXPECT_EQ(a.omega, b.omega) << what;
      EXPECT_EQ(a.v, b.v) << what;
      EXPECT_EQ(a.cycles, b.cycles) << what;
    }
  }
};

// (ROOT X X) for p = (ROOT X Y): every matrix subtree of X repeated.
std::unique_ptr<Program> doubled_omega(const Program& p) {
  auto q = std::make_unique<Program>(p);
  const int s = p.nodes[1].size;
  std::memcpy(&q->nodes[1 + s], &p.nodes[1], sizeof(Node) * s);
  q->count = static_cast<std::uint16_t>(1 + 2 * s);
  q->nodes[0].size = q->count;
  return q;
}

// Reuses of `expr` a frame: of matrix operations, or with
// &SharedSubtrees::scalar_reuses of scalar subtrees.
double reuses_a_frame(Pair& t, const std::string& expr,
                      std::uint64_t (SharedSubtrees::*count)() const = &SharedSubtrees::reuses) {
  const std::uint64_t before = (t.shared.get()->*count)();
  t.expect_same(*program(expr), expr, 2);
  return static_cast<double>((t.shared.get()->*count)() - before) / 2;
}

TEST(SharedSubtrees, ARepeatedFilterIsComputedOnceAndChargedTwice) {
  Pair t;
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (STDV (ADD IMAGE 3) 0.5)) (MMEAN (STDV (ADD IMAGE 3) 0.5)))"), 1)
      << "the STDV; its ADD is cheap and computed again";
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (STDV IMAGE 0.5)) (MMEAN (MAX (STDV IMAGE 0.5) 0.1)))"), 1);
}

TEST(SharedSubtrees, AReusedWideMedianIsChargedAsWide) {
  Pair t;
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (MEDIAN (MUL IMAGE 4) 0.9)) (MMEAN (MEDIAN (MUL IMAGE 4) 0.9)))"), 1);
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (MEDIAN IMAGE 0.4)) (MMEAN (MEDIAN IMAGE 0.4)))"), 1);
}

TEST(SharedSubtrees, EqualInValueIsEqual) {
  Pair t;
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (STDV IMAGE 0.2)) (MMEAN (STDV IMAGE 1.2)))"), 1)
      << "0.2 and 1.2 both give the 3x3 window";
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (STDV IMAGE 0.2)) (MMEAN (STDV IMAGE (ADD 1 0.2))))"), 1);
  EXPECT_EQ(
      reuses_a_frame(t, "(ROOT (CoGH (CONV IMAGE [1 2 1 0 0 0 -1 -2 -1])) (CoGV (CONV IMAGE [1 2 1 0 0 0 -1 -2 -1])))"),
      1)
      << "equal masks in two constants";
}

TEST(SharedSubtrees, OnlyEqualValuesAreShared) {
  Pair t;
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (MEDIAN IMAGE 0.2)) (CoGV (MEDIAN IMAGE 0.9)))"), 0) << "3x3 and 7x7";
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (MEDIAN IMAGE 0.2)) (CoGV (MEAN IMAGE 0.2)))"), 0) << "another filter";
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (STDV (ADD IMAGE 3) 0.2)) (CoGV (STDV (ADD IMAGE 4) 0.2)))"), 0)
      << "another input";
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (STDV (ADD IMAGE 3) 0.2)) (CoGV (STDV (ADD 3 IMAGE) 0.2)))"), 0)
      << "equal in value, but another signature: not recognised (and not claimed)";
  EXPECT_EQ(
      reuses_a_frame(t, "(ROOT (CoGH (CONV IMAGE [1 2 1 0 0 0 -1 -2 -1])) (CoGV (CONV IMAGE [1 2 1 0 0 0 -1 -2 1])))"),
      0)
      << "another mask";
  EXPECT_EQ(reuses_a_frame(t, "(ROOT (CoGH (DIV IMAGE (STDV IMAGE 0.2))) (CoGV (DIV (STDV IMAGE 0.2) IMAGE)))"), 1)
      << "the STDV only: the divisions' inputs are swapped";
}

TEST(SharedSubtrees, TheFirstOccurrenceMayBeInABranchNotTaken) {
  Pair t;
  for (const char* e : {"(ROOT (IfThenElse 1 2 (CoGH (STDV IMAGE 0.5)) 0) (CoGV (STDV IMAGE 0.5)))",
                        "(ROOT (IfThenElse 2 1 (CoGH (STDV IMAGE 0.5)) 0) (CoGV (STDV IMAGE 0.5)))",
                        "(ROOT (CoGH (IfThenElse 2 1 (MIN (STDV IMAGE 0.5) 0.1) (MAX IMAGE 0.1))) "
                        "(CoGV (MIN (STDV IMAGE 0.5) 0.1)))"}) {
    t.expect_same(*program(e), e);
  }
}

TEST(SharedSubtrees, EverySignatureRepeatedGivesTheSameResultsAndAChangedProgramIsPlannedAgain) {
  Pair t;  // one SharedSubtrees across all programs: each program's masks are read when it changes
  const std::uint64_t scalars_before = t.shared->scalar_reuses();
  for (const std::string& e : test::every_signature_programs()) {
    const auto p = program(e);
    t.expect_same(*p, e, 2);
    const auto q = doubled_omega(*p);
    ASSERT_TRUE(check_program(*q).ok) << e;
    t.expect_same(*q, "doubled " + e, 2);
  }
  EXPECT_GT(t.shared->scalar_reuses(), scalars_before) << "(ROOT X X): the second X";
}

// Scalar subtrees shared by structure, a repeat taken from the first
// occurrence evaluated in the frame.
double scalar_reuses_a_frame(Pair& t, const std::string& expr) {
  return reuses_a_frame(t, expr, &SharedSubtrees::scalar_reuses);
}

TEST(SharedSubtrees, ARepeatedScalarSubtreeIsEvaluatedOnceAndChargedEachTime) {
  Pair t;
  // The reference controller's shape: its test on the line's mean in both branches.
  const char* reference =
      "(ROOT (IfThenElse (MMEAN (THRESH (SUB 255 (EXTRACT IMAGE 0 1 1 0.7)) 160)) 0.1 3 "
      "(MUL -4 (CoGH (THRESH (SUB 255 (EXTRACT IMAGE 0 1 1 0.7)) 160)))) "
      "(IfThenElse (MMEAN (THRESH (SUB 255 (EXTRACT IMAGE 0 1 1 0.7)) 160)) 0.1 0.1 0.3))";
  EXPECT_EQ(scalar_reuses_a_frame(t, reference), 1);
  EXPECT_EQ(scalar_reuses_a_frame(t, "(ROOT (CoGH (STDV IMAGE 0.5)) (ADD 1 (CoGH (STDV IMAGE 0.5))))"), 1);
  EXPECT_EQ(scalar_reuses_a_frame(t, "(ROOT (CoGH (STDV IMAGE 0.5)) (CoGH (STDV IMAGE 0.7)))"), 0)
      << "by structure only: 0.5 and 0.7 are one window but not one writing";
  EXPECT_EQ(scalar_reuses_a_frame(t, "(ROOT (ADD 1 2) (ADD 1 2))"), 0) << "reads no matrix: cheap";
  EXPECT_EQ(scalar_reuses_a_frame(t, "(ROOT (IfThenElse 2 1 (CoGH IMAGE) 0) (CoGH IMAGE))"), 0)
      << "the first occurrence is in the branch not taken, the second is evaluated";
  EXPECT_EQ(scalar_reuses_a_frame(t, "(ROOT (IfThenElse 2 1 (CoGH IMAGE) (CoGH IMAGE)) (CoGH IMAGE))"), 1)
      << "the second occurrence, evaluated first, serves the third";
}

TEST(SharedSubtrees, AScalarSubtreeThatWritesIsEvaluatedEveryTime) {
  Pair t;
  // The second WRITE to register 0 must come after the first: order matters.
  const char* e =
      "(ROOT (ADD (MMEAN (ADD IMAGE (WRITE 0 (CoGH IMAGE)))) (WRITE 0 (MMEAN IMAGE))) "
      "(ADD (MMEAN (ADD IMAGE (WRITE 0 (CoGH IMAGE)))) (READ 0)))";
  const auto p = program(e);
  ASSERT_TRUE(check_program(*p).ok);
  EXPECT_EQ(scalar_reuses_a_frame(t, e), 1) << "only (CoGH IMAGE), inside the writes, not the MMEAN around them";
  t.plain->reset_state();
  t.sharing->reset_state();
  test::TestRng rng(5);
  const std::vector<std::uint8_t> img = test::line_image(rng, 160, 120);
  t.plain->set_image(img.data(), 160, 120, 160);
  t.sharing->set_image(img.data(), 160, 120, 160);
  for (int frame = 0; frame < 3; ++frame) {
    const EvalResult a = t.plain->run(*p), b = t.sharing->run(*p);
    EXPECT_EQ(a.v, b.v) << "frame " << frame << ": READ sees the last WRITE of the frame before";
    EXPECT_EQ(a.cycles, b.cycles);
  }
}

TEST(SharedSubtrees, ATallyCountsEveryOccurrence) {
  Pair t;
  const auto p = program("(ROOT (CoGH (STDV IMAGE 0.5)) (MMEAN (STDV IMAGE 0.5)))");
  test::TestRng rng(3);
  const std::vector<std::uint8_t> img = test::line_image(rng, 160, 120);
  t.plain->set_image(img.data(), 160, 120, 160);
  t.sharing->set_image(img.data(), 160, 120, 160);
  CostTally a, b;
  t.plain->run(*p, &a);
  const std::uint64_t before = t.shared->reuses();
  t.sharing->run(*p, &b);
  EXPECT_EQ(t.shared->reuses(), before) << "not shared while tallying";
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

}  // namespace
}  // namespace korevo
