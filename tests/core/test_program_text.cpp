// Program files: parsing, printing, and refusing bad input with a clear place
// and reason.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "korevo/core/program_text.hpp"

namespace korevo {
namespace {

struct Parsed {
  bool ok;
  Error err;
  std::unique_ptr<Program> p = std::make_unique<Program>();
};

Parsed parse_file_text(const std::string& text) {
  Parsed r;
  r.ok = parse_program(text, *r.p, r.err);
  return r;
}

Parsed parse_expr(const std::string& text) {
  Parsed r;
  r.ok = parse_expression(text, *r.p, r.err);
  return r;
}

void expect_refused(const std::string& expr, const std::string& reason_part, int column = 0) {
  const Parsed r = parse_expr(expr);
  const std::string shown = expr.substr(0, 100);
  EXPECT_FALSE(r.ok) << shown;
  EXPECT_NE(r.err.message.find(reason_part), std::string::npos) << shown << " -> " << r.err.message;
  if (column) {
    EXPECT_EQ(r.err.column, column) << shown << " -> " << r.err.message;
  }
}

TEST(ProgramText, ParsesTheIssueExample) {
  const Parsed r = parse_file_text(";; korevo-program 1\n(ROOT (CoGH (THRESH IMAGE 60)) 0.2)\n");
  ASSERT_TRUE(r.ok) << r.err.message;
  ASSERT_EQ(r.p->count, 6);
  EXPECT_EQ(r.p->op(0), Op::ROOT);
  EXPECT_EQ(r.p->op(1), Op::CoGH);
  EXPECT_EQ(r.p->op(2), Op::THRESH);
  EXPECT_EQ(r.p->op(3), Op::IMAGE);
  EXPECT_EQ(r.p->nodes[4].value, 60 * kOne);
  EXPECT_EQ(r.p->nodes[5].value, 13107);  // 0.2 * 65536 = 13107.2
  EXPECT_EQ(r.p->nodes[0].size, 6);
  EXPECT_EQ(r.p->nodes[1].size, 4);
}

TEST(ProgramText, ResolvesPolymorphicSignatures) {
  const Parsed r = parse_expr("(ROOT (MMEAN (ADD 1 IMAGE)) (ADD 1 2))");
  ASSERT_TRUE(r.ok) << r.err.message;
  EXPECT_EQ(r.p->signature(2).ret, Type::Matrix);
  EXPECT_EQ(r.p->signature(2).args[0], Type::Scalar);
  EXPECT_EQ(r.p->signature(2).args[1], Type::Matrix);
  EXPECT_EQ(r.p->signature(5).ret, Type::Scalar);
}

TEST(ProgramText, PrintThenParseGivesTheSameProgram) {
  const char* exprs[] = {
      "(ROOT (CoGH (THRESH IMAGE 60)) 0.2)",
      "(ROOT (IfThenElse (MMEAN IMAGE) 100.5 (CoGV (CONV IMAGE [1 -2 3 -4 5 -6 7 -8 16])) -0.00002) 32767.99998)",
      "(ROOT (MMEAN (EXTRACT (MEDIAN IMAGE 0.5) 0.1 0.2 0.3 0.4)) -32768)",
  };
  for (const char* e : exprs) {
    const Parsed a = parse_expr(e);
    ASSERT_TRUE(a.ok) << e << ": " << a.err.message;
    const std::string text = format_program(*a.p, "generation: 3\nseed: 7");
    const Parsed b = parse_file_text(text);
    ASSERT_TRUE(b.ok) << text << ": " << b.err.message;
    ASSERT_EQ(a.p->count, b.p->count);
    for (int i = 0; i < a.p->count; ++i) {
      EXPECT_EQ(a.p->nodes[i].sig, b.p->nodes[i].sig);
      EXPECT_EQ(a.p->nodes[i].size, b.p->nodes[i].size);
      EXPECT_EQ(a.p->nodes[i].value, b.p->nodes[i].value);
    }
    EXPECT_EQ(format_expression(*a.p), format_expression(*b.p));
  }
}

TEST(ProgramText, FixedLiteralsRoundTripEveryValueTried) {
  const Fixed samples[] = {0, 1, -1, 2, kOne, -kOne, kOne / 3, 12345678, -98765432, kFixedMax, kFixedMin, 65535};
  for (Fixed v : samples) {
    Fixed back = 0;
    ASSERT_TRUE(parse_fixed(format_fixed(v), back)) << format_fixed(v);
    EXPECT_EQ(back, v) << format_fixed(v);
  }
  for (std::int64_t v = kFixedMin; v <= kFixedMax; v += 7919 * 131) {
    Fixed back = 0;
    const Fixed f = static_cast<Fixed>(v);
    ASSERT_TRUE(parse_fixed(format_fixed(f), back));
    ASSERT_EQ(back, f) << format_fixed(f);
  }
}

TEST(ProgramText, ParsesDecimalsExactly) {
  Fixed v;
  ASSERT_TRUE(parse_fixed("0.5", v));
  EXPECT_EQ(v, kOne / 2);
  ASSERT_TRUE(parse_fixed("-1.25", v));
  EXPECT_EQ(v, -kOne - kOne / 4);
  ASSERT_TRUE(parse_fixed(".75", v));
  EXPECT_EQ(v, 3 * kOne / 4);
  ASSERT_TRUE(parse_fixed("+3.", v));
  EXPECT_EQ(v, 3 * kOne);
  EXPECT_FALSE(parse_fixed("32768", v));
  EXPECT_FALSE(parse_fixed("1e3", v));
  EXPECT_FALSE(parse_fixed("-", v));
  EXPECT_FALSE(parse_fixed("0.1234567890123", v));  // 13 decimals
  EXPECT_FALSE(parse_fixed("nan", v));
}

TEST(ProgramText, RefusesBadHeaders) {
  EXPECT_FALSE(parse_file_text("(ROOT 1 2)").ok);
  const Parsed v3 = parse_file_text(";; korevo-program 3\n(ROOT 1 2)\n");
  EXPECT_FALSE(v3.ok);
  EXPECT_NE(v3.err.message.find("version 3 (this build reads 1 to 2)"), std::string::npos) << v3.err.message;
  EXPECT_FALSE(parse_file_text(";; korevo-program 0\n(ROOT 1 2)\n").ok);
  EXPECT_TRUE(parse_file_text(";; korevo-program 2\n(ROOT 1 2)\n").ok);
  EXPECT_FALSE(parse_file_text(";; korevo-program\n(ROOT 1 2)\n").ok);
  EXPECT_FALSE(parse_file_text("").ok);
  EXPECT_FALSE(parse_file_text(";; korevo-program1\n(ROOT 1 2)\n").ok);
  EXPECT_FALSE(parse_file_text(";; korevo-program 1 (ROOT 1 2)\n").ok);
  EXPECT_TRUE(parse_file_text("\n;; korevo-program 1\r\n(ROOT 1 2)").ok);
}

// The header's messages name the formats this build reads; a byte-order
// mark before it and blanks after its version are no error.
TEST(ProgramText, HeaderMessagesNameTheFormatsRead) {
  const std::string formats = "';; korevo-program N' (N from 1 to 2, this build's formats)";
  const Parsed empty = parse_file_text("");
  EXPECT_EQ(empty.err.message, "an empty file, not a korevo program: the first line must be " + formats);
  const Parsed blank = parse_file_text("\n  \n");
  EXPECT_EQ(blank.err.message, empty.err.message);
  const Parsed other = parse_file_text("(ROOT 1 2)\n");
  EXPECT_EQ(other.err.message, "not a korevo program: the first line must be " + formats);
  EXPECT_TRUE(parse_file_text("\xEF\xBB\xBF;; korevo-program 2\n(ROOT 1 2)\n").ok);
  EXPECT_TRUE(parse_file_text(";; korevo-program 2 \t\n(ROOT 1 2)\n").ok);
  EXPECT_TRUE(parse_file_text(";; korevo-program 1   \r\n(ROOT 1 2)\n").ok);
  const Parsed after = parse_file_text(";; korevo-program 2 x\n(ROOT 1 2)\n");
  EXPECT_EQ(after.err.message, "unexpected text after the header's version");
  // A mark anywhere else is text like any other.
  EXPECT_FALSE(parse_file_text("\n\xEF\xBB\xBF;; korevo-program 2\n(ROOT 1 2)\n").ok);
}

TEST(ProgramText, RefusesBadExpressionsNamingPlaceAndReason) {
  expect_refused("(ROOT (ADD 1 2) 0.2", "unclosed '('", 1);
  expect_refused("(ROOT (FOO 1) 2)", "unknown primitive 'FOO'", 8);
  expect_refused("(ROOT (add 1 2) 2)", "did you mean ADD?");
  expect_refused("(ROOT IMAGE 2)", "ROOT takes (Scalar, Scalar), got (Matrix, Scalar)");
  expect_refused("(ROOT (CoGH 1) 2)", "CoGH takes (Matrix), got (Scalar)");
  expect_refused("(ROOT (ADD 1) 2)", "ADD takes");
  expect_refused("(ROOT (ADD 1 2 3) 2)", "ADD takes");
  expect_refused("(ROOT 1 2 3)", "ROOT takes");
  expect_refused("(ROOT (ROOT 1 2) 2)", "ROOT may only stand at the top");
  expect_refused("(ADD 1 2)", "must be a ROOT expression");
  expect_refused("(ROOT 1 2) (ROOT 1 2)", "unexpected text after");
  expect_refused("(ROOT 1 99999)", "bad number '99999'", 9);
  expect_refused("(ROOT (CoGH (CONV IMAGE [1 2 3])) 1)", "9, 25 or 49 coefficients");
  expect_refused("(ROOT (CoGH (CONV IMAGE [1 2 3 4 5 6 7 8 17])) 1)", "mask coefficient 17 out of range");
  expect_refused("(ROOT (CoGH (CONV IMAGE 3)) 1)", "CONV takes (Matrix, Mask), got (Matrix, Scalar)");
  expect_refused("(ROOT (CoGH (MEDIAN IMAGE [1 2 1 2 4 2 1 2 1])) 1)", "MEDIAN takes");
  expect_refused("(ROOT (CoGH IMAGE) #)", "unexpected character '#'");
  expect_refused("(ROOT (CoGH IMAGE) ", "unclosed '('");
  expect_refused("(ROOT 1 ADD)", "ADD takes arguments");
  expect_refused("(ROOT (CoGH (IMAGE)) 1)", "IMAGE takes no arguments");
  expect_refused("", "no program expression");
  expect_refused("()", "expected a primitive's name");
  expect_refused(")", "')' where an argument was expected");
}

TEST(ProgramText, ReportsLinesAndColumns) {
  const Parsed r = parse_file_text(";; korevo-program 1\n; comment\n(ROOT\n  (CoGH IMAGE)\n  (BAD 1))\n");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.err.line, 5);
  EXPECT_EQ(r.err.column, 4);
  Error named = r.err;
  named.file = "p.kvp";
  EXPECT_EQ(named.to_string(), "p.kvp:5:4: unknown primitive 'BAD'");
  EXPECT_EQ(r.err.to_string(), "5:4: unknown primitive 'BAD'");
}

TEST(ProgramText, EnforcesDepthAndSizeLimits) {
  // Depth: ROOT at 1, then nested scalar ADDs.
  std::string deep = "(ROOT ";
  for (int i = 0; i < kMaxDepth - 1; ++i) deep += "(ADD 1 ";
  deep += "1";
  for (int i = 0; i < kMaxDepth - 1; ++i) deep += ")";
  deep += " 1)";
  expect_refused(deep, "deeper than 17");
  std::string ok_depth = "(ROOT ";
  for (int i = 0; i < kMaxDepth - 2; ++i) ok_depth += "(ADD 1 ";
  ok_depth += "1";
  for (int i = 0; i < kMaxDepth - 2; ++i) ok_depth += ")";
  ok_depth += " 1)";
  EXPECT_TRUE(parse_expr(ok_depth).ok) << parse_expr(ok_depth).err.message;

  // A pathological nesting of a million parentheses is refused, not recursed.
  std::string nested = "(ROOT ";
  for (int i = 0; i < 100000; ++i) nested += "(ADD 1 ";
  expect_refused(nested, "deeper than 17");

  // Node capacity: a wide, shallow tree of IfThenElse on scalars.
  std::string wide = "(ROOT (ADD ";
  std::function<void(int)> build = [&](int d) {
    if (d == 0) {
      wide += "1";
      return;
    }
    wide += "(IfThenElse ";
    for (int k = 0; k < 4; ++k) {
      build(d - 1);
      wide += " ";
    }
    wide += ")";
  };
  build(5);  // 4^5 leaves: far more than kMaxNodes
  wide += " 1) 1)";
  expect_refused(wide, "more than 512 nodes");
}

TEST(ProgramText, CountsMatrixTemporaries) {
  // (ADD (MAX IMAGE 0) (ADD (MAX IMAGE 0) ...)) holds one more computed matrix
  // per level: the deepest such chain within the depth limit needs 15 slots.
  const int levels = kMaxDepth - 4;
  std::string e = "(ROOT (MMEAN ";
  for (int i = 0; i < levels; ++i) e += "(ADD (MAX IMAGE 0) ";
  e += "(MAX IMAGE 0)";
  for (int i = 0; i < levels; ++i) e += ")";
  e += ") 1)";
  const Parsed r = parse_expr(e);
  ASSERT_TRUE(r.ok) << r.err.message;
  ProgramShape shape;
  ASSERT_TRUE(check_program(*r.p, &shape).ok);
  EXPECT_EQ(shape.depth, kMaxDepth);
  EXPECT_EQ(shape.matrix_slots, levels + 2);
  EXPECT_LE(shape.matrix_slots, kMatrixSlots);
  // IMAGE owns no slot: a chain of (ADD IMAGE ...) needs two at any depth.
  std::string images = "(ROOT (MMEAN ";
  for (int i = 0; i < kMaxDepth - 3; ++i) images += "(ADD IMAGE ";
  images += "IMAGE";
  for (int i = 0; i < kMaxDepth - 3; ++i) images += ")";
  images += ") 1)";
  const Parsed chain = parse_expr(images);
  ASSERT_TRUE(chain.ok) << chain.err.message;
  ASSERT_TRUE(check_program(*chain.p, &shape).ok);
  EXPECT_EQ(shape.matrix_slots, 2);
  // IfThenElse passes the branch's matrix up without holding one of its own.
  const Parsed ite = parse_expr("(ROOT (MMEAN (IfThenElse 1 2 (ADD IMAGE IMAGE) IMAGE)) 1)");
  ASSERT_TRUE(ite.ok);
  ASSERT_TRUE(check_program(*ite.p, &shape).ok);
  EXPECT_EQ(shape.matrix_slots, 1);
}

// Format 2 adds the state primitives; a program without them is still
// written as format 1, which older robot programs read.
TEST(ProgramText, StatePrimitivesNeedFormatTwoAndRoundTrip) {
  const std::string e = "(ROOT (WRITE 1 (ADD (READ 1) (CoGH IMAGE))) (READ 3))";
  const Parsed r = parse_file_text(";; korevo-program 2\n" + e + "\n");
  ASSERT_TRUE(r.ok) << r.err.to_string();
  EXPECT_TRUE(uses_state(*r.p));
  EXPECT_EQ(r.p->op(1), Op::WRITE);
  EXPECT_EQ(r.p->nodes[1].value, 1);
  EXPECT_EQ(r.p->nodes[6].value, 3);
  EXPECT_EQ(format_expression(*r.p), e);
  const std::string file = format_program(*r.p);
  EXPECT_EQ(file.rfind(";; korevo-program 2\n", 0), 0u) << file;
  const Parsed back = parse_file_text(file);
  ASSERT_TRUE(back.ok);
  EXPECT_EQ(format_expression(*back.p), e);

  const Parsed plain = parse_expr("(ROOT (CoGH IMAGE) 0.2)");
  ASSERT_TRUE(plain.ok);
  EXPECT_FALSE(uses_state(*plain.p));
  EXPECT_EQ(format_program(*plain.p).rfind(";; korevo-program 1\n", 0), 0u);

  const Parsed v1 = parse_file_text(";; korevo-program 1\n" + e + "\n");
  EXPECT_FALSE(v1.ok);
  EXPECT_NE(v1.err.message.find("WRITE needs program format 2"), std::string::npos) << v1.err.message;
  EXPECT_EQ(v1.err.line, 2);
}

// LASTOMEGA and LASTV are bare words like IMAGE, format 2 like READ.
TEST(ProgramText, LastOutputsAreBareTerminalsOfFormatTwo) {
  const std::string e = "(ROOT (MUL LASTOMEGA 0.9) (IfThenElse LASTV 0.1 0.3 LASTV))";
  const Parsed r = parse_file_text(";; korevo-program 2\n" + e + "\n");
  ASSERT_TRUE(r.ok) << r.err.to_string();
  EXPECT_TRUE(uses_state(*r.p));
  EXPECT_EQ(r.p->op(2), Op::LASTOMEGA);
  EXPECT_EQ(r.p->op(5), Op::LASTV);
  EXPECT_EQ(format_expression(*r.p), e);
  EXPECT_EQ(format_program(*r.p).rfind(";; korevo-program 2\n", 0), 0u);

  const Parsed v1 = parse_file_text(";; korevo-program 1\n(ROOT 0 LASTV)\n");
  EXPECT_FALSE(v1.ok);
  EXPECT_NE(v1.err.message.find("LASTV needs program format 2"), std::string::npos) << v1.err.message;
  expect_refused("(ROOT (LASTOMEGA) 0)", "LASTOMEGA takes no arguments: write LASTOMEGA, not (LASTOMEGA)");
  expect_refused("(ROOT (LASTV 1) 0)", "LASTV takes no arguments");
  expect_refused("(ROOT (MMEAN LASTV) 0)", "MMEAN takes (Matrix), got (Scalar)");
  expect_refused("(ROOT lastomega 0)", "did you mean LASTOMEGA?");
}

TEST(ProgramText, RefusesBadStateRegisters) {
  expect_refused("(ROOT (READ 4) 0)", "READ needs a register 0 to 3 first, got '4'", 13);
  expect_refused("(ROOT (READ) 0)", "READ needs a register");
  expect_refused("(ROOT (READ 0.5) 0)", "got '0.5'");
  expect_refused("(ROOT (READ -1) 0)", "got '-1'");
  expect_refused("(ROOT (WRITE 0) 0)", "WRITE takes (Scalar), got ()");
  expect_refused("(ROOT (WRITE 0 IMAGE) 0)", "WRITE takes (Scalar), got (Matrix)");
  expect_refused("(ROOT (READ 0 1) 0)", "READ takes (), got (Scalar)");
  expect_refused("(ROOT READ 0)", "READ takes arguments");
  Parsed r = parse_expr("(ROOT (READ 2) 0)");
  ASSERT_TRUE(r.ok);
  r.p->nodes[1].value = kStateRegisters;
  EXPECT_FALSE(check_program(*r.p).ok);
  r.p->nodes[1].value = -1;
  EXPECT_STREQ(check_program(*r.p).reason, "state register out of range");
}

TEST(ProgramText, CheckRefusesCorruptedNodeArrays) {
  Parsed r = parse_expr("(ROOT (CoGH (THRESH IMAGE 60)) 0.2)");
  ASSERT_TRUE(r.ok);
  Program bad = *r.p;
  bad.nodes[1].size = 7;
  EXPECT_FALSE(check_program(bad).ok);
  bad = *r.p;
  bad.nodes[3].sig = 200;
  EXPECT_FALSE(check_program(bad).ok);
  bad = *r.p;
  bad.count = 5;
  EXPECT_FALSE(check_program(bad).ok);
  bad = *r.p;
  bad.nodes[4].sig = static_cast<std::uint8_t>(first_signature(Op::IMAGE));
  EXPECT_FALSE(check_program(bad).ok);
}

}  // namespace
}  // namespace korevo
