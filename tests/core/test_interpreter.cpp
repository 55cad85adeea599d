// The interpreter's semantics: element-wise mixing of scalars and matrices,
// centre alignment, saturation, protected division, lazy IfThenElse, the
// reductions' units, and the cost accounting.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/kinematics.hpp"
#include "test_support.hpp"

namespace korevo {
namespace {

using test::program;

class InterpreterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    interp = std::make_unique<Interpreter>(test::counting_profile());
    set_uniform(100, 8, 6);
  }
  void set_uniform(std::uint8_t v, int w, int h) {
    std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h, v);
    ASSERT_TRUE(interp->set_image(img.data(), w, h, w));
  }
  void set_pixels(const std::vector<std::uint8_t>& img, int w, int h) {
    ASSERT_TRUE(interp->set_image(img.data(), w, h, w));
  }
  EvalResult run(const std::string& e) { return interp->run(*program(e)); }
  Fixed omega(const std::string& scalar_expr) { return run("(ROOT " + scalar_expr + " 0)").omega; }

  std::unique_ptr<Interpreter> interp;
};

TEST_F(InterpreterTest, RootReturnsItsTwoScalars) {
  const EvalResult r = run("(ROOT 0.5 -0.25)");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.omega, kOne / 2);
  EXPECT_EQ(r.v, -kOne / 4);
}

TEST_F(InterpreterTest, AnInterruptAbandonsTheEvaluationAndClearedChangesNothing) {
  const std::string e = "(ROOT (MMEAN (MEDIAN (ADD IMAGE 3) 0.9)) (CoGH IMAGE))";
  const EvalResult plain = run(e);
  volatile std::sig_atomic_t flag = 0;
  interp->set_interrupt(&flag);
  const EvalResult watched = run(e);
  EXPECT_TRUE(watched.ok);
  EXPECT_FALSE(watched.interrupted);
  EXPECT_EQ(watched.omega, plain.omega);
  EXPECT_EQ(watched.cycles, plain.cycles);
  flag = 1;
  const EvalResult stopped = run(e);
  EXPECT_FALSE(stopped.ok);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.omega, 0);
  EXPECT_LT(stopped.cycles, plain.cycles);  // no kernel was charged
  flag = 0;
  EXPECT_EQ(run(e).omega, plain.omega);  // the next evaluation is whole again
  interp->set_interrupt(nullptr);
}

TEST_F(InterpreterTest, ScalarArithmetic) {
  EXPECT_EQ(omega("(ADD 1.5 2)"), 3 * kOne + kOne / 2);
  EXPECT_EQ(omega("(SUB 1 3)"), -2 * kOne);
  EXPECT_EQ(omega("(MUL -0.5 3)"), -3 * kOne / 2);
  EXPECT_EQ(omega("(DIV 1 4)"), kOne / 4);
  EXPECT_EQ(omega("(DIV 5 0)"), kOne);                                           // protected
  EXPECT_EQ(omega("(DIV 5 0.003)"), kOne);                                       // below 1/256: protected
  EXPECT_EQ(omega("(DIV 1 0.004)"), div_round(std::int64_t{kOne} * kOne, 262));  // 0.004 is 262 / 65536
}

TEST_F(InterpreterTest, MatrixScalarMixing) {
  // The image is uniformly 100: MMEAN reads back the element-wise result.
  EXPECT_EQ(omega("(MMEAN (ADD IMAGE 2.5))"), 103 * kOne);  // 2.5 joins as 3 (nearest, ties away)
  EXPECT_EQ(omega("(MMEAN (ADD 2.4 IMAGE))"), 102 * kOne);
  EXPECT_EQ(omega("(MMEAN (SUB IMAGE 30))"), 70 * kOne);
  EXPECT_EQ(omega("(MMEAN (SUB 30 IMAGE))"), -70 * kOne);
  EXPECT_EQ(omega("(MMEAN (MUL IMAGE 0.255))"), 26 * kOne);  // 0.255 is 16712 / 65536: 25.5005 -> 26
  EXPECT_EQ(omega("(MMEAN (MUL -0.5 IMAGE))"), -50 * kOne);
  EXPECT_EQ(omega("(MMEAN (DIV IMAGE 4))"), 25 * kOne);
  EXPECT_EQ(omega("(MMEAN (DIV IMAGE 0))"), kOne);              // protected: every element 1
  EXPECT_EQ(omega("(MMEAN (DIV 250 IMAGE))"), 3 * kOne);        // 2.5 -> 3
  EXPECT_EQ(omega("(MMEAN (DIV 250 (SUB IMAGE 100)))"), kOne);  // divisor 0 -> 1
}

TEST_F(InterpreterTest, MatrixMatrixAndSaturation) {
  EXPECT_EQ(omega("(MMEAN (ADD IMAGE IMAGE))"), 200 * kOne);
  EXPECT_EQ(omega("(MMEAN (SUB IMAGE IMAGE))"), 0);
  EXPECT_EQ(omega("(MMEAN (MUL IMAGE IMAGE))"), 10000 * kOne);
  EXPECT_EQ(omega("(MMEAN (MUL (MUL IMAGE IMAGE) IMAGE))"), 32767 * kOne);  // saturates, no wrap
  EXPECT_EQ(omega("(MMEAN (SUB (MUL -1 (MUL IMAGE IMAGE)) (MUL IMAGE IMAGE)))"), -20000 * kOne);
  EXPECT_EQ(omega("(MMEAN (MUL (MUL -1 (MUL IMAGE IMAGE)) IMAGE))"), -32768 * kOne);
  EXPECT_EQ(omega("(MMEAN (DIV IMAGE (ADD IMAGE IMAGE)))"), kOne);  // 0.5 -> 1
  EXPECT_EQ(omega("(MMEAN (DIV IMAGE (SUB IMAGE IMAGE)))"), kOne);  // protected
  EXPECT_EQ(omega("(MMEAN (ADD (ADD IMAGE 30000) 30000))"), 32767 * kOne);
  EXPECT_EQ(omega("(MMEAN (SUB -32768 IMAGE))"), -32768 * kOne);
}

TEST_F(InterpreterTest, DifferentSizesAlignOnCentresAndKeepTheOverlap) {
  // An 8x6 image with value x + 10 y; EXTRACT a 4x2 window at the top-left.
  std::vector<std::uint8_t> img(48);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) img[y * 8 + x] = static_cast<std::uint8_t>(x + 10 * y);
  set_pixels(img, 8, 6);
  // window: w = 0.5 * 8 = 4, h = 0.34 * 6 = 2; at x0 = 0, y0 = 0.
  // SUB aligns the 8x6 image's centre with the window: the image's overlap
  // starts at x = (8-4)/2 = 2, y = (6-2)/2 = 2. Difference = (x+2 + 10(y+2)) - (x + 10 y) = 22.
  EXPECT_EQ(omega("(MMEAN (SUB IMAGE (EXTRACT IMAGE 0 0 0.5 0.34)))"), 22 * kOne);
  EXPECT_EQ(omega("(MMEAN (SUB (EXTRACT IMAGE 0 0 0.5 0.34) IMAGE))"), -22 * kOne);
  // The result has the overlap's size: its mean covers 4x2 elements.
  EXPECT_EQ(omega("(MMEAN (EXTRACT IMAGE 0 0 0.5 0.34))"),
            (15 * kOne) / 10 + 5 * kOne);  // mean of x in 0..3, y in 0..1
}

TEST_F(InterpreterTest, ExtractWindowsAreClampedAndNeverEmpty) {
  std::vector<std::uint8_t> img(48);
  for (int i = 0; i < 48; ++i) img[i] = static_cast<std::uint8_t>(i);
  set_pixels(img, 8, 6);
  EXPECT_EQ(omega("(MMEAN (EXTRACT IMAGE 1 1 0 0))"), 47 * kOne);                   // 1x1 at the bottom-right
  EXPECT_EQ(omega("(MMEAN (EXTRACT IMAGE 0 0 0 0))"), 0);                           // 1x1 at the top-left
  EXPECT_EQ(omega("(MMEAN (EXTRACT IMAGE -5 200 -1 9))"), omega("(MMEAN IMAGE)"));  // |s| clamped to 1: all
}

TEST_F(InterpreterTest, IfThenElseEvaluatesOnlyTheBranchTaken) {
  // a < b picks the third argument.
  EXPECT_EQ(omega("(IfThenElse 1 2 10 20)"), 10 * kOne);
  EXPECT_EQ(omega("(IfThenElse 2 1 10 20)"), 20 * kOne);
  EXPECT_EQ(omega("(IfThenElse 1 1 10 20)"), 20 * kOne);
  // The untaken branch costs nothing: a median over the image only shows in
  // the cycles when it runs.
  const EvalResult cheap = run("(ROOT (IfThenElse 1 2 0 (MMEAN (MEDIAN IMAGE 0.9))) 0)");
  const EvalResult costly = run("(ROOT (IfThenElse 2 1 0 (MMEAN (MEDIAN IMAGE 0.9))) 0)");
  const EvalResult alone = run("(ROOT 0 0)");
  const CostProfile c = test::counting_profile();
  const std::int64_t ite = c.op[cost_entry(first_signature(Op::IfThenElse))].cycles(0);
  const std::int64_t constant = c.op[cost_entry(first_signature(Op::Constant))].cycles(0);
  EXPECT_EQ(cheap.cycles, alone.cycles + ite + 2 * constant);
  EXPECT_GT(costly.cycles, cheap.cycles + 48);
  // Matrix branches too.
  EXPECT_EQ(omega("(MMEAN (IfThenElse 1 2 (ADD IMAGE 1) (SUB IMAGE 1)))"), 101 * kOne);
  EXPECT_EQ(omega("(MMEAN (IfThenElse 2 1 (ADD IMAGE 1) (SUB IMAGE 1)))"), 99 * kOne);
}

TEST_F(InterpreterTest, CentresOfGravityAreNormalised) {
  std::vector<std::uint8_t> img(8 * 6, 0);
  img[0 * 8 + 7] = 50;  // top-right corner only
  set_pixels(img, 8, 6);
  EXPECT_EQ(omega("(CoGH IMAGE)"), kOne);   // right edge = +1
  EXPECT_EQ(omega("(CoGV IMAGE)"), -kOne);  // top edge = -1
  img.assign(48, 0);
  img[5 * 8 + 0] = 50;  // bottom-left
  set_pixels(img, 8, 6);
  EXPECT_EQ(omega("(CoGH IMAGE)"), -kOne);
  EXPECT_EQ(omega("(CoGV IMAGE)"), kOne);
  set_uniform(0, 8, 6);
  EXPECT_EQ(omega("(CoGH IMAGE)"), 0);          // empty: the centre
  EXPECT_EQ(omega("(CoGV (SUB IMAGE 5))"), 0);  // negative weights count as zero
  set_uniform(9, 8, 6);
  EXPECT_EQ(omega("(CoGH IMAGE)"), 0);  // uniform: the centre
  // Columns 4..7 bright: mean x = 5.5, (2*5.5 - 7) / 7 = 4/7.
  img.assign(48, 0);
  for (int y = 0; y < 6; ++y)
    for (int x = 4; x < 8; ++x) img[y * 8 + x] = 200;
  set_pixels(img, 8, 6);
  EXPECT_EQ(omega("(CoGH IMAGE)"), 37449);  // 4/7 * 65536 = 37449.14
}

TEST_F(InterpreterTest, ThresholdIsBinary) {
  std::vector<std::uint8_t> img(48);
  for (int i = 0; i < 48; ++i) img[i] = static_cast<std::uint8_t>(i * 5);
  set_pixels(img, 8, 6);
  // Elements > 60: i*5 > 60 for i >= 13, so 35 of 48 are 255.
  EXPECT_EQ(omega("(MMEAN (THRESH IMAGE 60))"), div_round(std::int64_t{35} * 255 * kOne, 48));
  EXPECT_EQ(omega("(MMEAN (THRESH IMAGE 60.5))"), div_round(std::int64_t{35} * 255 * kOne, 48));
  EXPECT_EQ(omega("(MMEAN (THRESH IMAGE 59.9))"), div_round(std::int64_t{36} * 255 * kOne, 48));
  EXPECT_EQ(omega("(MMEAN (THRESH IMAGE -1))"), 255 * kOne);
}

TEST_F(InterpreterTest, CostsFollowTheProfile) {
  const CostProfile c = test::counting_profile();
  // ROOT + two constants.
  const std::int64_t base = c.op[cost_entry(first_signature(Op::ROOT))].cycles(0) +
                            2 * c.op[cost_entry(first_signature(Op::Constant))].cycles(0);
  EXPECT_EQ(run("(ROOT 1 2)").cycles, base);
  // THRESH costs base + 1 cycle a pixel (48), IMAGE and MMEAN their entries.
  const int thresh = first_signature(Op::THRESH), image = first_signature(Op::IMAGE),
            mmean = first_signature(Op::MMEAN);
  const std::int64_t expected = base + c.op[cost_entry(thresh)].cycles(48) + c.op[cost_entry(image)].cycles(0) +
                                c.op[cost_entry(mmean)].cycles(48);
  EXPECT_EQ(run("(ROOT (MMEAN (THRESH IMAGE 60)) 2)").cycles, expected);
  // A median's entry depends on the mask side its scalar picks.
  const int median = first_signature(Op::MEDIAN);
  const EvalResult m3 = run("(ROOT (MMEAN (MEDIAN IMAGE 0)) 0)");
  const EvalResult m7 = run("(ROOT (MMEAN (MEDIAN IMAGE 0.9)) 0)");
  EXPECT_EQ(m7.cycles - m3.cycles, c.op[cost_entry(median, 7)].base - c.op[cost_entry(median, 3)].base);
}

TEST_F(InterpreterTest, RefusesToRunWithoutAnImage) {
  Interpreter fresh(test::counting_profile());
  const EvalResult r = fresh.run(*program("(ROOT 1 2)"));
  EXPECT_FALSE(r.ok);
  std::vector<std::uint8_t> big(static_cast<std::size_t>(kMaxWidth + 2) * 2, 0);
  EXPECT_FALSE(fresh.set_image(big.data(), kMaxWidth + 1, 2, kMaxWidth + 2));
}

TEST_F(InterpreterTest, HonoursTheRowStride) {
  // A 4x2 image in a buffer with 7 bytes a row; padding bytes are 255.
  std::vector<std::uint8_t> buf = {10, 20, 30, 40, 255, 255, 255, 50, 60, 70, 80, 255, 255, 255};
  ASSERT_TRUE(interp->set_image(buf.data(), 4, 2, 7));
  EXPECT_EQ(omega("(MMEAN IMAGE)"), 45 * kOne);
}

// The state primitives: READ gives the register as the frame began, WRITE
// sets it for the next frame (the last write of a frame wins, reads never see
// the frame's own writes), a failed run commits nothing, and reset_state and
// set_state put the registers where they are told.
TEST_F(InterpreterTest, StateRegistersCarryValuesFromOneFrameToTheNext) {
  const auto counter = program("(ROOT (WRITE 0 (ADD (READ 0) 1)) (READ 0))");
  EXPECT_EQ(interp->state(), ProgramState{});
  for (int frame = 0; frame < 4; ++frame) {
    const EvalResult r = interp->run(*counter);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.omega, (frame + 1) * kOne);  // WRITE returns what it stores
    EXPECT_EQ(r.v, frame * kOne);            // READ: the value as the frame began
  }
  EXPECT_EQ(interp->state().reg[0], 4 * kOne);
  interp->reset_state();
  EXPECT_EQ(interp->run(*counter).v, 0);

  // Two writes to one register: the later in evaluation order (V after omega) wins.
  interp->reset_state();
  interp->run(*program("(ROOT (WRITE 2 5) (WRITE 2 7))"));
  EXPECT_EQ(interp->state().reg[2], 7 * kOne);
  EXPECT_EQ(interp->state().reg[1], 0);
  // A write in the branch not taken does not happen.
  interp->run(*program("(ROOT (IfThenElse 1 0 (WRITE 2 9) 3) (READ 2))"));
  EXPECT_EQ(interp->state().reg[2], 7 * kOne);

  ProgramState s;
  s.reg[1] = -3 * kOne;
  interp->set_state(s);
  EXPECT_EQ(interp->run(*program("(ROOT (READ 1) 0)")).omega, -3 * kOne);
}

TEST_F(InterpreterTest, AFailedRunLeavesTheStateAsItWas) {
  const auto p = program("(ROOT (WRITE 1 (MMEAN (MEDIAN IMAGE 0.9))) (WRITE 0 4))");
  volatile std::sig_atomic_t flag = 1;
  interp->set_interrupt(&flag);
  EXPECT_FALSE(interp->run(*p).ok);
  EXPECT_EQ(interp->state(), ProgramState{});
  flag = 0;
  EXPECT_TRUE(interp->run(*p).ok);
  EXPECT_EQ(interp->state().reg[0], 4 * kOne);
  EXPECT_EQ(interp->state().reg[1], 100 * kOne);
  interp->set_interrupt(nullptr);
}

// LASTOMEGA and LASTV: ROOT's unclamped outputs of the last run that
// succeeded, 0 after reset_state; a failed run leaves them as they were.
TEST_F(InterpreterTest, LastOutputsAreTheOutputsOfTheFrameBefore) {
  const auto p = program("(ROOT (ADD LASTOMEGA 1.5) (SUB LASTV (MUL LASTOMEGA 2)))");
  interp->reset_state();
  Fixed omega = 0, v = 0;
  for (int frame = 0; frame < 5; ++frame) {
    const EvalResult r = interp->run(*p);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.omega, fixed_add(omega, 3 * kOne / 2)) << frame;
    EXPECT_EQ(r.v, fixed_sub(v, fixed_mul(omega, 2 * kOne))) << frame;
    omega = r.omega;
    v = r.v;
    EXPECT_EQ(interp->state().last_omega, omega);
    EXPECT_EQ(interp->state().last_v, v);
  }
  EXPECT_EQ(omega, 15 * kOne / 2);
  // Unclamped: far beyond any wheel's limit.
  const auto big = program("(ROOT (MUL 1000 1000) (SUB 0 LASTOMEGA))");
  ASSERT_TRUE(interp->run(*big).ok);
  EXPECT_EQ(interp->state().last_omega, fixed_from_int(32767) + (kOne - 1));  // saturated, not clamped
  EXPECT_EQ(interp->run(*big).v, -interp->state().last_omega);

  const auto slow = program("(ROOT (ADD LASTOMEGA (MMEAN (MEDIAN IMAGE 0.9))) 0)");
  interp->reset_state();
  EXPECT_EQ(interp->state(), ProgramState{});
  volatile std::sig_atomic_t flag = 1;
  interp->set_interrupt(&flag);
  EXPECT_FALSE(interp->run(*slow).ok);
  EXPECT_EQ(interp->state(), ProgramState{});
  flag = 0;
  interp->set_interrupt(nullptr);
  EXPECT_EQ(interp->run(*slow).omega, 100 * kOne);
  EXPECT_EQ(interp->run(*slow).omega, 200 * kOne);
  ProgramState s;
  s.last_omega = -kOne;
  interp->set_state(s);
  EXPECT_EQ(interp->run(*slow).omega, 99 * kOne);
}

TEST_F(InterpreterTest, StatePrimitivesAreCharged) {
  const CostProfile c = test::counting_profile();
  const std::int64_t root = c.op[cost_entry(first_signature(Op::ROOT))].cycles(0);
  const std::int64_t constant = c.op[cost_entry(first_signature(Op::Constant))].cycles(0);
  const std::int64_t read = c.op[cost_entry(first_signature(Op::READ))].cycles(0);
  const std::int64_t write = c.op[cost_entry(first_signature(Op::WRITE))].cycles(0);
  EXPECT_NE(read, write);
  EXPECT_EQ(run("(ROOT (WRITE 0 1) (READ 0))").cycles, root + write + constant + read);
  const std::int64_t last_omega = c.op[cost_entry(first_signature(Op::LASTOMEGA))].cycles(0);
  const std::int64_t last_v = c.op[cost_entry(first_signature(Op::LASTV))].cycles(0);
  EXPECT_EQ(run("(ROOT LASTOMEGA LASTV)").cycles, root + last_omega + last_v);
}

TEST(Kinematics, Equation3WithClamping) {
  const Fixed b = kOne / 8, vmax = 19660;  // B = 0.125 m, 0.3 m/s
  const DriveLimits lim{b, vmax, 4 * kOne, vmax};
  DriveCommand c = drive_command(kOne, 13107, lim);  // omega 1 rad/s, V 0.2 m/s
  EXPECT_EQ(c.left, 13107 - 4096);                   // V - omega B / 2
  EXPECT_EQ(c.right, 13107 + 4096);                  // V + omega B / 2
  c = drive_command(100 * kOne, 5 * kOne, lim);      // clamped to omega 4, V 0.3
  EXPECT_EQ(c.omega, 4 * kOne);
  EXPECT_EQ(c.v, vmax);
  EXPECT_EQ(c.left, vmax - 16384);
  EXPECT_EQ(c.right, vmax);  // 0.55 m/s clamped to the wheel limit
  c = drive_command(-kOne, -13107, lim);
  EXPECT_EQ(c.left, -13107 + 4096);
  EXPECT_EQ(c.right, -13107 - 4096);
}

TEST(Interpreter, EveryProgramOfEverySignatureRuns) {
  auto interp = std::make_unique<Interpreter>(test::counting_profile());
  test::TestRng rng(5);
  const std::vector<std::uint8_t> img = test::line_image(rng, 160, 120);
  ASSERT_TRUE(interp->set_image(img.data(), 160, 120, 160));
  for (const std::string& e : test::every_signature_programs()) {
    const EvalResult r = interp->run(*program(e));
    EXPECT_TRUE(r.ok) << e;
    EXPECT_GT(r.cycles, 0) << e;
  }
}

// The tally says what each entry was charged for: under a profile of whole
// cycles a pixel, it reproduces the evaluation's cycles exactly, and it
// counts only the branch an IfThenElse takes.
TEST(Interpreter, TheCostTallyAccountsForEveryCycle) {
  CostProfile p{};
  for (int e = 0; e < kCostEntryCount; ++e) p.op[e] = {10 + 3 * e, (e % 5) * 256};
  auto interp = std::make_unique<Interpreter>(p);
  test::TestRng rng(9);
  const std::vector<std::uint8_t> img = test::line_image(rng, 40, 30);
  ASSERT_TRUE(interp->set_image(img.data(), 40, 30, 40));
  CostTally t;
  for (const std::string& e : test::every_signature_programs()) {
    const EvalResult r = interp->run(*program(e), &t);
    std::int64_t sum = 0;
    for (int k = 0; k < kCostEntryCount; ++k)
      sum += p.op[k].base * t.calls[k] + p.op[k].per_pixel_q8 / 256 * t.pixels[k];
    EXPECT_EQ(sum, r.cycles) << e;
    EXPECT_EQ(t.calls[cost_entry(first_signature(Op::ROOT))], 1) << e;
  }
  interp->run(*program("(ROOT (IfThenElse 0 1 (MMEAN (THRESH IMAGE 9)) (CoGH IMAGE)) 0)"), &t);
  EXPECT_EQ(t.calls[cost_entry(first_signature(Op::THRESH))], 1);
  EXPECT_EQ(t.pixels[cost_entry(first_signature(Op::THRESH))], 40 * 30);
  EXPECT_EQ(t.calls[cost_entry(first_signature(Op::CoGH))], 0);
  // Without a tally nothing is counted, and the next tally starts from zero.
  interp->run(*program("(ROOT (CoGH IMAGE) 0)"));
  interp->run(*program("(ROOT 1 2)"), &t);
  EXPECT_EQ(t.calls[cost_entry(first_signature(Op::THRESH))], 0);
  EXPECT_EQ(t.calls[cost_entry(first_signature(Op::Constant))], 2);
}

// MEDIAN 5x5 and 7x7, and STDV, are charged the entry of the kernel the
// robot runs on their input: for MEDIAN the histogram's when its values span
// at most 256, the network's otherwise (a camera image times 4 spans more);
// for STDV the 32-bit one while every |element| < 32768 / n.
TEST(Interpreter, AMedianOrStdvOfAWideInputIsChargedTheWideEntry) {
  auto interp = std::make_unique<Interpreter>(test::counting_profile());
  test::TestRng rng(3);
  const std::vector<std::uint8_t> img = test::line_image(rng, 40, 30);
  ASSERT_TRUE(interp->set_image(img.data(), 40, 30, 40));
  const int median = first_signature(Op::MEDIAN);
  CostTally t;
  for (const auto& [side, arg] : {std::pair{5, "0.4"}, std::pair{7, "0.9"}}) {
    const std::string narrow = std::string("(ROOT (MMEAN (MEDIAN IMAGE ") + arg + ")) 0)";
    const std::string wide = std::string("(ROOT (MMEAN (MEDIAN (MUL IMAGE 4) ") + arg + ")) 0)";
    ASSERT_TRUE(interp->run(*program(narrow), &t).ok);
    EXPECT_EQ(t.calls[cost_entry(median, side)], 1) << narrow;
    EXPECT_EQ(t.calls[cost_entry(median, side, true)], 0) << narrow;
    ASSERT_TRUE(interp->run(*program(wide), &t).ok);
    EXPECT_EQ(t.calls[cost_entry(median, side)], 0) << wide;
    EXPECT_EQ(t.calls[cost_entry(median, side, true)], 1) << wide;
    EXPECT_NE(cost_entry(median, side), cost_entry(median, side, true));
  }
  // 3x3 has one kernel, hence one entry.
  EXPECT_EQ(cost_entry(median, 3, true), cost_entry(median, 3));
  // STDV in 64 bits from |element| >= 32768 / 9 at 3x3: a camera image times 40.
  const int stdv = first_signature(Op::STDV);
  ASSERT_TRUE(interp->run(*program("(ROOT (MMEAN (STDV (MUL IMAGE 40) 0)) 0)"), &t).ok);
  EXPECT_EQ(t.calls[cost_entry(stdv, 3, true)], 1);
  EXPECT_EQ(t.calls[cost_entry(stdv, 3)], 0);
  ASSERT_TRUE(interp->run(*program("(ROOT (MMEAN (STDV (MUL IMAGE 4) 0)) 0)"), &t).ok);
  EXPECT_EQ(t.calls[cost_entry(stdv, 3)], 1) << "under 3641 at 3x3";
  ASSERT_TRUE(interp->run(*program("(ROOT (MMEAN (STDV (MUL IMAGE 40) 0.9)) 0)"), &t).ok);
  EXPECT_EQ(t.calls[cost_entry(stdv, 7, true)], 1) << "over 668 at 7x7";
  char name[24];
  cost_entry_name(cost_entry(median, 7, true), name);
  EXPECT_STREQ(name, "MEDIAN.7.wide");
  cost_entry_name(cost_entry(median, 7), name);
  EXPECT_STREQ(name, "MEDIAN.7");
  cost_entry_name(cost_entry(stdv, 3, true), name);
  EXPECT_STREQ(name, "STDV.3.wide");
}

}  // namespace
}  // namespace korevo
