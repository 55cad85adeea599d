#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "korevo/core/program_text.hpp"

namespace korevo::test {

std::unique_ptr<Program> program(const std::string& expr) {
  auto p = std::make_unique<Program>();
  Error err;
  EXPECT_TRUE(parse_expression(expr, *p, err, "expr")) << err.to_string();
  return p;
}

CostProfile counting_profile() {
  CostProfile c{};
  for (int e = 0; e < kCostEntryCount; ++e) c.op[e] = {e + 1, 256};
  return c;
}

const std::vector<std::string>& every_signature_programs() {
  static const std::vector<std::string> programs = {
      "(ROOT (ADD 1.5 -0.25) (SUB 2 3))",
      "(ROOT (MUL 0.5 -3) (DIV 7 2))",
      "(ROOT (MMEAN (ADD 3 IMAGE)) (MMEAN (ADD IMAGE 3)))",
      "(ROOT (MMEAN (ADD IMAGE IMAGE)) (MMEAN (SUB IMAGE (EXTRACT IMAGE 0.5 0.5 0.5 0.5))))",
      "(ROOT (MMEAN (SUB 255 IMAGE)) (MMEAN (SUB IMAGE 100)))",
      "(ROOT (MMEAN (MUL 0.5 IMAGE)) (MMEAN (MUL IMAGE (MUL IMAGE 0.01))))",
      "(ROOT (MMEAN (DIV 1000 IMAGE)) (MMEAN (DIV IMAGE 0.75)))",
      "(ROOT (MMEAN (DIV IMAGE (ADD IMAGE 1))) (IfThenElse 1 2 3 4))",
      "(ROOT (MMEAN (IfThenElse (MMEAN IMAGE) 100 IMAGE (THRESH IMAGE 50))) 0)",
      "(ROOT (CoGH (MAX IMAGE 0.1)) (CoGV (MIN IMAGE 0.5)))",
      "(ROOT (MMEAN (MEAN IMAGE 0.9)) (MMEAN (MEDIAN IMAGE 0.4)))",
      "(ROOT (MMEAN (STDV IMAGE 0.7)) (MMEAN (MEDIAN (THRESH IMAGE 100) 0.8)))",
      "(ROOT (CoGH (CONV IMAGE [1 2 1 2 4 2 1 2 1])) (MMEAN (CONV IMAGE "
      "[0 0 0 0 0 0 0 0 0 0 0 0 16 0 0 0 0 0 0 0 0 0 0 0 0])))",
      "(ROOT (CoGH (THRESH IMAGE 60)) 0.2)",
      "(ROOT (CoGV (EXTRACT IMAGE 0 1 1 0.3)) (MMEAN (MEDIAN IMAGE 2)))",
      "(ROOT (WRITE 0 (ADD (READ 0) (CoGH IMAGE))) (READ 3))",
      "(ROOT (ADD LASTOMEGA (CoGH IMAGE)) (SUB 0.3 (MUL LASTV 0.5)))",
  };
  return programs;
}

}  // namespace korevo::test
