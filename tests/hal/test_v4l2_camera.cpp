// The V4L2 camera driver against an emulated V4L2 device behind the
// system-call seam: configuration, streaming, the newest frame, EAGAIN,
// error-flagged buffers, EIO, ENODEV, POLLERR, a stall, EINTR, a changed
// format.
#include <gtest/gtest.h>

#include "../support/emulated_kernel.hpp"
#include "korevo/config/config.hpp"
#include "robot_run.hpp"
#include "korevo/hal/v4l2_camera.hpp"

namespace korevo::hal {
namespace {

struct CameraTest : ::testing::Test {
  test::EmulatedKernel k;
  V4l2Settings settings = robot::camera_settings(config::RobotDescription{});  // the KoreBot's
  std::int64_t deadline(std::int64_t us) { return k.now + us; }
};

TEST_F(CameraTest, OpensInYuv420AndHonoursThePaddedStride) {
  settings.exposure = 200;
  settings.gain = 40;
  V4l2Camera cam(k, settings);
  ASSERT_TRUE(cam.open()) << cam.error().to_string();
  EXPECT_EQ(cam.width(), 160);
  EXPECT_EQ(cam.bytes_per_line(), 176);
  EXPECT_EQ(cam.image_size(), 176u * 120 * 3 / 2);
  EXPECT_EQ(k.camera.buffers.size(), 3u);
  EXPECT_TRUE(k.camera.streaming);
  // Fixed exposure and gain: automatic control off, then the value.
  ASSERT_EQ(k.camera.controls_set.size(), 4u);
  EXPECT_EQ(k.camera.controls_set[0],
            (std::pair<std::uint32_t, std::int32_t>{V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL}));
  EXPECT_EQ(k.camera.controls_set[1], (std::pair<std::uint32_t, std::int32_t>{V4L2_CID_EXPOSURE_ABSOLUTE, 200}));
  EXPECT_EQ(k.camera.controls_set[3], (std::pair<std::uint32_t, std::int32_t>{V4L2_CID_GAIN, 40}));
  const std::vector<CameraControl> controls = cam.controls();
  ASSERT_EQ(controls.size(), 2u);
  EXPECT_EQ(controls[1].name, "Gain");
}

TEST_F(CameraTest, WaitsForAFrameThenDeliversTheNewestAndCountsDrops) {
  V4l2Camera cam(k, settings);
  ASSERT_TRUE(cam.open());
  Frame f;
  // Frame 0 is captured at once; frame 1 needs a wait (EAGAIN, then poll).
  ASSERT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
  EXPECT_EQ(f.sequence, 0u);
  const std::int64_t t0 = k.now;
  ASSERT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
  EXPECT_EQ(f.sequence, 1u);
  EXPECT_EQ(k.now - t0, 33'333);  // the poll waited for the frame
  EXPECT_EQ(f.bytes_per_line, 176);
  EXPECT_EQ(f.data[0], 1);    // the data is frame 1's
  EXPECT_EQ(f.data[176], 1);  // row 1 starts after the padding
  // A slow program: 100 ms pass. Frames 2, 3, 4 wait (two buffers are
  // queued, one is held); the newest is delivered and the others re-queued.
  k.sleep_us(100'000);
  ASSERT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
  EXPECT_GE(f.sequence, 3u);
  EXPECT_EQ(cam.stats().dropped, f.sequence - 2);
  EXPECT_EQ(f.capture_us, k.camera.stream_start_us + f.sequence * 33'333);
}

TEST_F(CameraTest, SkipsAnErrorFlaggedBuffer) {
  k.camera.error_sequence = 1;
  V4l2Camera cam(k, settings);
  ASSERT_TRUE(cam.open());
  Frame f;
  ASSERT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
  ASSERT_EQ(cam.next_frame(deadline(200'000), f), CameraStatus::Ok);
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_EQ(cam.stats().error_buffers, 1u);
}

TEST_F(CameraTest, StallIsATimeoutAtTheDeadline) {
  V4l2Camera cam(k, settings);
  ASSERT_TRUE(cam.open());
  Frame f;
  ASSERT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
  k.camera.stalled = true;
  const std::int64_t d = deadline(200'000);
  EXPECT_EQ(cam.next_frame(d, f), CameraStatus::Timeout);
  EXPECT_GE(k.now, d);
}

TEST_F(CameraTest, EioAndEnodevCloseAndReopenWithBackOff) {
  for (const int e : {EIO, ENODEV}) {
    test::EmulatedKernel kk;
    V4l2Camera cam(kk, settings);
    ASSERT_TRUE(cam.open());
    Frame f;
    ASSERT_EQ(cam.next_frame(kk.now + 100'000, f), CameraStatus::Ok);
    kk.camera.dqbuf_errno = e;
    EXPECT_EQ(cam.next_frame(kk.now + 100'000, f), CameraStatus::Fault) << e;
    EXPECT_FALSE(cam.is_open());
    EXPECT_NE(cam.error().to_string().find("VIDIOC_DQBUF failed"), std::string::npos);
    // The next call waits out the back-off (100 ms), reopens and streams.
    const std::int64_t t = kk.now;
    CameraStatus s = cam.next_frame(kk.now + 50'000, f);
    EXPECT_EQ(s, CameraStatus::Fault);  // the back-off is longer than this deadline
    s = cam.next_frame(kk.now + 500'000, f);
    EXPECT_EQ(s, CameraStatus::Ok);
    EXPECT_GE(kk.now - t, settings.reopen_backoff_us);
    EXPECT_EQ(cam.stats().reopens, 1u);
    EXPECT_EQ(kk.camera.opens, 2);
  }
}

TEST_F(CameraTest, PollErrorIsAFault) {
  V4l2Camera cam(k, settings);
  ASSERT_TRUE(cam.open());
  Frame f;
  ASSERT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
  k.camera.pollerr = true;
  EXPECT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Fault);
  EXPECT_FALSE(cam.is_open());
}

TEST_F(CameraTest, InterruptedCallsAreRetried) {
  k.camera.eintr = 3;
  V4l2Camera cam(k, settings);
  ASSERT_TRUE(cam.open()) << cam.error().to_string();
  EXPECT_EQ(cam.stats().interrupted, 3u);
  Frame f;
  k.camera.eintr = 2;
  EXPECT_EQ(cam.next_frame(deadline(100'000), f), CameraStatus::Ok);
}

TEST_F(CameraTest, AChangedFormatOrSizeIsRefusedClearly) {
  k.camera.pixelformat = V4L2_PIX_FMT_YUYV;
  V4l2Camera cam(k, settings);
  EXPECT_FALSE(cam.open());
  EXPECT_NE(cam.error().to_string().find("does not offer YUV420"), std::string::npos) << cam.error().to_string();
  EXPECT_FALSE(cam.is_open());
  k.camera.pixelformat = V4L2_PIX_FMT_YUV420;
  k.camera.width = 176;
  k.camera.height = 144;
  EXPECT_FALSE(cam.open());
  EXPECT_NE(cam.error().to_string().find("176x144 instead of 160x120"), std::string::npos) << cam.error().to_string();
  k.camera.present = false;
  EXPECT_FALSE(cam.open());
  EXPECT_NE(cam.error().to_string().find("/dev/video0: cannot open"), std::string::npos) << cam.error().to_string();
}

}  // namespace
}  // namespace korevo::hal
