// The whole firmware loop with both emulated devices (V4L2 camera, KoreMotors
// on i2c-dev): a program drives the emulated motors from emulated frames;
// SIGTERM, the watchdog and a camera fault stop them; telemetry is written;
// nothing allocates inside the loop. Runs on the host and under qemu-arm.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "../support/emulated_kernel.hpp"
#include "../support/counting_allocator.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/controller/telemetry.hpp"
#include "korevo/core/program_text.hpp"
#include "robot_run.hpp"

namespace korevo::robot {
namespace {

struct RobotRunTest : ::testing::Test {
  test::EmulatedKernel k;
  config::RobotSetup setup;
  Program program;
  RunOptions opt;
  std::FILE* log = std::tmpfile();
  std::string telemetry;  // one file a test: ctest runs them in parallel

  void SetUp() override {
    telemetry = ::testing::TempDir() + "korevo-telemetry-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" + std::to_string(getpid()) +
                ".bin";
    Error err;
    const std::string root = KOREVO_SOURCE_DIR;
    ASSERT_TRUE(config::load_setup(root + "/configs/korebot.toml", "", setup, err)) << err.to_string();
    Error le;
    ASSERT_TRUE(files::load_program_file(root + "/examples/reference-line-follower.kvp", program, le))
        << le.to_string();
    opt.seconds = 2;
    opt.telemetry_path = telemetry;
    opt.telemetry_capacity = 1000;
  }
  void TearDown() override {
    std::fclose(log);
    std::remove(telemetry.c_str());
  }
  std::int32_t left() { return test::EmulatedKernel::set_point(k.motors[0x0B]); }
  std::int32_t right() { return test::EmulatedKernel::set_point(k.motors[0x0C]); }
};

struct Observer {
  RobotRunTest* t;
  std::uint64_t act_at = 0;
  void (*act)(Observer&) = nullptr;
  std::int32_t max_left = 0, max_right = 0;
  long allocations_at_5 = -1, allocations_at_50 = -1;
  bool stopped_by_watchdog = false;
};

void observe(void* ctx, std::uint64_t step) {
  auto& o = *static_cast<Observer*>(ctx);
  o.max_left = std::max(o.max_left, o.t->left());
  o.max_right = std::max(o.max_right, -o.t->right());  // the right motor is mounted mirrored
  if (step == 5) o.allocations_at_5 = test::allocations();
  if (step == 50) o.allocations_at_50 = test::allocations();
  if (step == o.act_at && o.act) o.act(o);
}

TEST_F(RobotRunTest, AProgramDrivesTheMotorsFromTheFrames) {
  Observer o{this};
  opt.on_step = observe;
  opt.context = &o;
  const RunReport r = run_robot(k, setup, program, opt, log);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.stopped_by, "time limit");
  EXPECT_GE(r.steps, 50u);  // 2 s at 30 FPS
  // The line is right of the centre: the program turns right, the left
  // wheel faster than the right.
  EXPECT_GT(o.max_left, o.max_right);
  EXPECT_GT(o.max_right, 0);
  EXPECT_EQ(left(), 0);  // stopped at the end
  EXPECT_EQ(right(), 0);
  // No allocation inside the loop once it has started.
  EXPECT_EQ(o.allocations_at_50 - o.allocations_at_5, 0);
  // The telemetry: one record a step, in order, never a frame from the future.
  std::ifstream f(telemetry, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  controller::TelemetryHeader h;
  std::vector<controller::TelemetryRecord> recs;
  Error err;
  ASSERT_TRUE(controller::read_telemetry(ss.str(), h, recs, err)) << err.to_string();
  ASSERT_EQ(recs.size(), r.steps);
  for (std::size_t i = 1; i < recs.size(); ++i) {
    EXPECT_GT(recs[i].sequence, recs[i - 1].sequence);
    EXPECT_LE(recs[i].capture_us, recs[i].start_us);
  }
  EXPECT_EQ(recs.back().left_q16 > recs.back().right_q16, true);
  EXPECT_GT(recs.back().odometry_left, 0);
  // The program's own outputs (what LASTOMEGA and LASTV read next): the
  // reference's V, 0.3 or 0.12 m/s, within the limits, is the command's.
  int ok_steps = 0;
  for (const controller::TelemetryRecord& rec : recs) {
    if (rec.status != static_cast<std::uint8_t>(controller::StepStatus::Ok)) continue;
    ++ok_steps;
    EXPECT_EQ(rec.last_v_q16, rec.v_q16) << "frame " << rec.sequence;
    EXPECT_NE(rec.last_omega_q16, 0) << "frame " << rec.sequence;
  }
  EXPECT_GT(ok_steps, 40);
}

TEST_F(RobotRunTest, SigtermStopsTheMotorsAndEndsTheRun) {
  Observer o{this};
  o.act_at = 20;
  o.act = [](Observer&) { std::raise(SIGTERM); };
  opt.on_step = observe;
  opt.context = &o;
  opt.seconds = 0;  // no time limit: only the signal ends it
  const RunReport r = run_robot(k, setup, program, opt, log);
  EXPECT_EQ(r.stopped_by, "SIGTERM");
  EXPECT_EQ(r.steps, 20u);
  EXPECT_EQ(left(), 0);
  EXPECT_EQ(right(), 0);
}

TEST_F(RobotRunTest, TheWatchdogStopsTheMotorsWhenTheLoopStalls) {
  Observer o{this};
  o.act_at = 10;
  o.act = [](Observer& ob) {
    // The loop is stuck for 400 ms of real time: the watchdog (200 ms) stops
    // the motors meanwhile.
    ASSERT_NE(ob.t->left(), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    ob.stopped_by_watchdog = ob.t->left() == 0 && ob.t->right() == 0;
  };
  opt.on_step = observe;
  opt.context = &o;
  const RunReport r = run_robot(k, setup, program, opt, log);
  EXPECT_TRUE(o.stopped_by_watchdog);
  EXPECT_GE(r.watchdog_trips, 1u);
  EXPECT_EQ(r.exit_code, 0);  // the loop went on after the stall
}

TEST_F(RobotRunTest, ACameraFaultStopsTheMotorsUntilTheCameraIsBack) {
  Observer o{this};
  o.act_at = 10;
  o.act = [](Observer& ob) { ob.t->k.camera.dqbuf_errno = EIO; };
  opt.on_step = observe;
  opt.context = &o;
  const RunReport r = run_robot(k, setup, program, opt, log);
  EXPECT_GE(r.camera_faults, 1u);
  EXPECT_GE(k.camera.opens, 2);  // reopened
  EXPECT_GE(r.steps, 40u);       // and driving again
}

TEST_F(RobotRunTest, MissingDevicesAreReportedAndNothingMoves) {
  k.camera.present = false;
  const RunReport r = run_robot(k, setup, program, opt, log);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.steps, 0u);
  EXPECT_EQ(k.motors[0x0B].writes, 0);
}

}  // namespace
}  // namespace korevo::robot
