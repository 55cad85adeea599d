// The simulated board's robot time: frames are captured every period, become
// available after the camera's latency, the newest is delivered and never one
// from the future; waiting for a frame and spending cycles are what advance
// the world; the controller loop runs on it unchanged.
#include <gtest/gtest.h>

#include <vector>

#include "../core/test_support.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/hal/simulated_board.hpp"

namespace korevo {
namespace {

// Records what the board asks of the world; renders a frame whose first
// byte is the sequence number.
class RecordingWorld final : public hal::SimulatedWorld {
 public:
  void advance_to(std::int64_t t_ns) override {
    EXPECT_GE(t_ns, time_ns) << "time went backwards";
    time_ns = t_ns;
  }
  void capture(std::uint32_t sequence) override { captures.push_back({sequence, time_ns}); }
  void render(std::uint32_t sequence, std::uint8_t* yuv) override {
    rendered.push_back(sequence);
    std::fill(yuv, yuv + 160 * 120 * 3 / 2, std::uint8_t{100});
    yuv[0] = static_cast<std::uint8_t>(sequence);
  }
  void command_wheels(std::int32_t l, std::int32_t r) override { commands.push_back({l, r, time_ns}); }
  hal::Odometry odometry() override { return hal::Odometry{7, 9, 0}; }

  struct Capture {
    std::uint32_t sequence;
    std::int64_t t_ns;
  };
  struct Command {
    std::int32_t left, right;
    std::int64_t t_ns;
  };
  std::int64_t time_ns = 0;
  std::vector<Capture> captures;
  std::vector<std::uint32_t> rendered;
  std::vector<Command> commands;
};

constexpr std::int64_t kPeriod = 33'333'333;

hal::SimulatedCameraTiming timing(std::int64_t latency_ns) {
  hal::SimulatedCameraTiming t;
  t.latency_ns = latency_ns;
  return t;
}

TEST(SimulatedBoard, CapturesEveryPeriodAsTimePasses) {
  RecordingWorld world;
  hal::SimulatedBoard board(world, timing(0));
  board.wait_until_ns(5 * kPeriod + 1);
  ASSERT_EQ(world.captures.size(), 6u);  // frames 0..5
  for (std::uint32_t k = 0; k < 6; ++k) {
    EXPECT_EQ(world.captures[k].sequence, k);
    EXPECT_EQ(world.captures[k].t_ns, k * kPeriod);  // the world was at the shutter's instant
  }
  EXPECT_EQ(world.time_ns, 5 * kPeriod + 1);
}

TEST(SimulatedBoard, DeliversTheNewestFrameAfterItsLatency) {
  RecordingWorld world;
  const std::int64_t latency = 10'000'000;
  hal::SimulatedBoard board(world, timing(latency));
  hal::Frame f;
  // At t = 0 nothing is ready: the camera waits for frame 0 until 10 ms.
  ASSERT_EQ(board.next_frame(1'000'000, f), hal::CameraStatus::Ok);
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(board.now_ns(), latency);
  EXPECT_EQ(f.capture_us, 0);
  // A slow program: 100 ms of cycles. Frames 1, 2 and 3 have come; 3 is the newest.
  board.elapse(40'000'000, 400'000'000);
  ASSERT_EQ(board.next_frame(board.now_us() + 1'000'000, f), hal::CameraStatus::Ok);
  EXPECT_EQ(f.sequence, 3u);
  EXPECT_EQ(f.capture_us, 3 * kPeriod / 1000);
  EXPECT_LE(f.capture_us * 1000 + latency, board.now_ns());  // never from the future
  EXPECT_EQ(f.data[0], 3);
  // A fast one: the next frame is waited for, not repeated.
  board.elapse(4'000, 400'000'000);
  ASSERT_EQ(board.next_frame(board.now_us() + 1'000'000, f), hal::CameraStatus::Ok);
  EXPECT_EQ(f.sequence, 4u);
  EXPECT_EQ(board.now_ns(), 4 * kPeriod + latency);
  EXPECT_EQ(world.rendered, (std::vector<std::uint32_t>{0, 3, 4}));  // skipped frames are never rendered
}

TEST(SimulatedBoard, TimesOutAtTheDeadline) {
  RecordingWorld world;
  hal::SimulatedBoard board(world, timing(0));
  hal::Frame f;
  ASSERT_EQ(board.next_frame(0, f), hal::CameraStatus::Ok);            // frame 0 at t = 0
  EXPECT_EQ(board.next_frame(20'000, f), hal::CameraStatus::Timeout);  // frame 1 comes at 33.3 ms
  EXPECT_EQ(board.now_us(), 20'000);
}

TEST(SimulatedBoard, CyclesAdvanceTimeExactly) {
  RecordingWorld world;
  hal::SimulatedBoard board(world, timing(0));
  for (int k = 0; k < 3; ++k) board.elapse(1, 3);  // 1/3 s, three times
  EXPECT_EQ(board.now_ns(), 1'000'000'000);
}

TEST(SimulatedBoard, TheControllerLoopRunsOnIt) {
  RecordingWorld world;
  hal::SimulatedBoard board(world, timing(33'000'000));
  auto interp = std::make_unique<Interpreter>(test::counting_profile());
  controller::ControllerConfig cc;
  cc.limits = DriveLimits{fixed_from_int(1) / 10, fixed_from_int(1), fixed_from_int(5), fixed_from_int(1)};
  controller::LocalEvaluator local(*interp);
  controller::Controller loop(board.board(), local, cc);
  const auto program = test::program("(ROOT 0.5 0.25)");
  std::uint32_t last = 0;
  for (int k = 0; k < 20; ++k) {
    const controller::StepReport r = loop.step(*program);
    ASSERT_EQ(r.status, controller::StepStatus::Ok);
    EXPECT_LE(r.capture_us + 33'000, r.start_us);
    if (k > 0) {
      EXPECT_GT(r.sequence, last);
    }
    last = r.sequence;
  }
  ASSERT_EQ(world.commands.size(), 20u);
  // omega 0.5, V 0.25, B 0.1 by equation 3: v_l = 0.225, v_r = 0.275 m/s.
  const DriveCommand expected = drive_command(kOne / 2, kOne / 4, cc.limits);
  EXPECT_EQ(world.commands.back().left, expected.left);
  EXPECT_EQ(world.commands.back().right, expected.right);
  EXPECT_NEAR(expected.left / 65536.0, 0.225, 1e-4);
  hal::Odometry o;
  ASSERT_TRUE(board.read_odometry(o));
  EXPECT_EQ(o.left, 7);
  EXPECT_EQ(o.time_us, board.now_us());
}

}  // namespace
}  // namespace korevo
