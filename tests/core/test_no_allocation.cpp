// Evaluation allocates nothing: every operator new is counted by a replaced
// global allocator while programs of every signature run on several frames.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "../controller/test_board.hpp"
#include "../support/counting_allocator.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/core/interpreter.hpp"
#include "test_support.hpp"

namespace korevo {
namespace {

TEST(NoAllocation, EvaluationMakesNoHeapAllocation) {
  auto interp = std::make_unique<Interpreter>(test::counting_profile());
  std::vector<std::unique_ptr<Program>> programs;
  for (const std::string& e : test::every_signature_programs()) programs.push_back(test::program(e));
  test::TestRng rng(3);
  std::vector<std::vector<std::uint8_t>> frames;
  for (int f = 0; f < 3; ++f) frames.push_back(test::line_image(rng, 160, 120));

  const long before = test::allocations();
  std::int64_t total_cycles = 0;
  for (int round = 0; round < 3; ++round)
    for (const auto& frame : frames) {
      ASSERT_TRUE(interp->set_image(frame.data(), 160, 120, 160));
      for (const auto& p : programs) total_cycles += interp->run(*p).cycles;
    }
  const long during = test::allocations() - before;
  EXPECT_EQ(during, 0);
  EXPECT_GT(total_cycles, 0);
  // The counter works: an allocation outside evaluation is seen.
  auto probe = std::make_unique<int>(1);
  EXPECT_GT(test::allocations() - before, during);
}

TEST(NoAllocation, ControllerStepsMakeNoHeapAllocation) {
  test::ManualClock clock;
  test::TestRng rng(4);
  test::PeriodicCamera camera(clock, test::yuv_from_gray(test::line_image(rng, 160, 120), 160, 120), 160, 120, 33'333);
  test::RecordingMotors motors;
  auto interp = std::make_unique<Interpreter>(test::counting_profile());
  controller::LocalEvaluator local(*interp);
  controller::Controller ctl(hal::Board{camera, motors, clock}, local, {});
  std::vector<std::unique_ptr<Program>> programs;
  for (const std::string& e : test::every_signature_programs()) programs.push_back(test::program(e));
  const long before = test::allocations();
  int ok = 0;
  for (int round = 0; round < 2; ++round)
    for (const auto& p : programs) ok += ctl.step(*p).status == controller::StepStatus::Ok;
  EXPECT_EQ(test::allocations() - before, 0);
  EXPECT_EQ(ok, 2 * static_cast<int>(programs.size()));
}

}  // namespace
}  // namespace korevo
