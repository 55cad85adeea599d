// The controller loop: the newest frame, the program, equation 3, the
// motors; robot time advanced by the profile's costs; faults stop the motors.
#include <gtest/gtest.h>

#include <memory>

#include "../core/test_support.hpp"
#include "korevo/controller/controller.hpp"
#include "test_board.hpp"

namespace korevo {
namespace {

using controller::Controller;
using controller::StepStatus;

struct Rig {
  explicit Rig(std::int64_t period_us = 33'333) {
    test::TestRng rng(9);
    camera = std::make_unique<test::PeriodicCamera>(
        clock, test::yuv_from_gray(test::line_image(rng, 160, 120), 160, 120), 160, 120, period_us);
    CostProfile p = test::counting_profile();
    p.cpu_hz = 400'000'000;
    p.frame_readout = {1000, 256};  // 1000 + 19200 cycles
    p.loop_overhead_cycles = 4000;
    p.motor_command_us = 1000;
    interp = std::make_unique<Interpreter>(p);
    cfg.limits = {kOne / 10, kOne * 3 / 10, 6 * kOne, kOne * 3 / 10};
    local = std::make_unique<controller::LocalEvaluator>(*interp);
    ctl = std::make_unique<Controller>(hal::Board{*camera, motors, clock}, *local, cfg);
  }
  test::ManualClock clock;
  std::unique_ptr<test::PeriodicCamera> camera;
  test::RecordingMotors motors;
  std::unique_ptr<Interpreter> interp;
  std::unique_ptr<controller::LocalEvaluator> local;
  controller::ControllerConfig cfg;
  std::unique_ptr<Controller> ctl;
};

TEST(Controller, CommandsTheMotorsByEquation3) {
  Rig rig;
  const auto p = test::program("(ROOT 1 0.2)");  // omega 1 rad/s, V 0.2 m/s
  const auto r = rig.ctl->step(*p);
  ASSERT_EQ(r.status, StepStatus::Ok);
  const DriveCommand want = drive_command(kOne, 13107, rig.cfg.limits);
  EXPECT_EQ(rig.motors.left, want.left);
  EXPECT_EQ(rig.motors.right, want.right);
  EXPECT_LT(rig.motors.left, rig.motors.right);  // a left turn
  EXPECT_EQ(rig.motors.commands, 1);
}

TEST(Controller, RobotTimeAdvancesByTheProfilesCosts) {
  Rig rig;
  const auto p = test::program("(ROOT (CoGH (THRESH IMAGE 60)) 0.2)");
  const auto r = rig.ctl->step(*p);
  ASSERT_EQ(r.status, StepStatus::Ok);
  EXPECT_EQ(r.sequence, 0u);
  EXPECT_EQ(r.start_us, 0);
  // Frame read-out, then program and loop overhead, then 1000 us of I2C; each
  // part converted to microseconds at 400 MHz on its own (integer division).
  EXPECT_GT(r.program_cycles, 19200);  // THRESH and CoGH over 19200 pixels
  const std::int64_t us = (1000 + 19200) / 400 + (r.program_cycles + 4000) / 400 + 1000;
  EXPECT_EQ(r.end_us, us);
  EXPECT_EQ(rig.clock.now, r.end_us);
}

TEST(Controller, TakesTheNewestFrameAndNeverOneFromTheFuture) {
  Rig rig;
  const auto fast = test::program("(ROOT 0 0.1)");
  // A fast program waits for each frame: consecutive sequences.
  for (std::uint32_t k = 0; k < 3; ++k) {
    const auto r = rig.ctl->step(*fast);
    ASSERT_EQ(r.status, StepStatus::Ok);
    EXPECT_EQ(r.sequence, k);
    EXPECT_LE(r.capture_us, r.start_us);
  }
  // A program that costs 100 ms of robot time skips frames.
  rig.clock.elapse(40'000'000, 400'000'000);  // 100 ms pass
  const auto r = rig.ctl->step(*fast);
  ASSERT_EQ(r.status, StepStatus::Ok);
  EXPECT_GT(r.sequence, 3u);
  EXPECT_LE(r.capture_us, r.start_us);
  EXPECT_GT(r.capture_us + 33'333, r.start_us);  // the newest one captured by then
}

TEST(Controller, FaultsStopTheMotors) {
  Rig rig;
  const auto p = test::program("(ROOT 0 0.2)");
  ASSERT_EQ(rig.ctl->step(*p).status, StepStatus::Ok);
  EXPECT_NE(rig.motors.left, 0);
  rig.camera->stalled = true;
  const auto t = rig.ctl->step(*p);
  EXPECT_EQ(t.status, StepStatus::CameraTimeout);
  EXPECT_EQ(rig.motors.left, 0);
  EXPECT_EQ(rig.motors.stops, 1);
  EXPECT_EQ(t.end_us - t.start_us, 0);
  rig.camera->stalled = false;
  rig.camera->fault = true;
  EXPECT_EQ(rig.ctl->step(*p).status, StepStatus::CameraFault);
  EXPECT_EQ(rig.motors.stops, 2);
  rig.camera->fault = false;
  rig.motors.refuse = true;
  EXPECT_EQ(rig.ctl->step(*p).status, StepStatus::MotorFault);
  EXPECT_EQ(rig.motors.stops, 3);
  EXPECT_EQ(rig.motors.left, 0);
}

TEST(Controller, RefusesFramesItCannotRead) {
  test::ManualClock clock;
  test::PeriodicCamera short_frames(clock, std::vector<std::uint8_t>(100, 0), 160, 120, 33'333);
  test::RecordingMotors motors;
  Interpreter interp(test::counting_profile());
  controller::LocalEvaluator local(interp);
  Controller ctl(hal::Board{short_frames, motors, clock}, local, {});
  EXPECT_EQ(ctl.step(*test::program("(ROOT 0 0.2)")).status, StepStatus::BadFrame);
  EXPECT_EQ(motors.stops, 1);
  EXPECT_EQ(motors.commands, 0);
}

// The evaluation seam (as HIL uses it): the step charges the cycles the
// evaluator reports, not the profile's, and drives by its outputs.
class FixedEvaluator final : public controller::FrameEvaluator {
 public:
  explicit FixedEvaluator(const CostProfile& p) : profile_(p) {}
  controller::FrameOutputs evaluate(const Program&, const hal::Frame& f) override {
    last_sequence = f.sequence;
    controller::FrameOutputs o;
    o.ok = ok;
    o.omega = kOne / 2;
    o.v = kOne / 10;
    o.readout_cycles = 400'000;    // 1 ms at 400 MHz
    o.program_cycles = 4'000'000;  // 10 ms
    return o;
  }
  const CostProfile& profile() const override { return profile_; }
  bool ok = true;
  std::uint32_t last_sequence = 0;

 private:
  CostProfile profile_;
};

TEST(Controller, ChargesWhatItsEvaluatorMeasured) {
  Rig rig;
  CostProfile p = rig.interp->profile();
  FixedEvaluator remote(p);
  Controller ctl(hal::Board{*rig.camera, rig.motors, rig.clock}, remote, rig.cfg);
  const auto program = test::program("(ROOT 0 0)");  // the seam's outputs win over the program's
  const controller::StepReport r = ctl.step(*program);
  ASSERT_EQ(r.status, StepStatus::Ok);
  EXPECT_EQ(remote.last_sequence, r.sequence);
  EXPECT_EQ(r.program_cycles, 4'000'000);
  // 1 ms read-out + 10 ms evaluation + 10 us loop overhead (4000 cycles) + 1 ms motor command.
  EXPECT_EQ(r.end_us - r.start_us, 1'000 + 10'000 + 10 + 1'000);
  const DriveCommand want = drive_command(kOne / 2, kOne / 10, rig.cfg.limits);
  EXPECT_EQ(r.command.left, want.left);
  EXPECT_EQ(r.command.right, want.right);
  remote.ok = false;  // a failed remote evaluation stops the motors like a local one
  EXPECT_EQ(ctl.step(*program).status, StepStatus::EvalFailed);
  EXPECT_GE(rig.motors.stops, 1);
}

}  // namespace
}  // namespace korevo

#include "korevo/controller/telemetry.hpp"
#include "korevo/core/program_text.hpp"
#include <cstring>

namespace korevo::controller {
namespace {

// The telemetry ring keeps the newest records and reads back in order; a
// file that is not telemetry, or is cut short, is refused.
TEST(Telemetry, RingWrapsAndReadsBackInOrder) {
  std::string file(telemetry_bytes(4), '\0');
  TelemetryRing ring(file.data(), 4, 400'000'000);
  for (std::uint32_t k = 0; k < 10; ++k) {
    TelemetryRecord r{};
    r.sequence = k;
    r.program_cycles = 1000 + k;
    ring.append(r);
  }
  TelemetryHeader h;
  std::vector<TelemetryRecord> recs;
  Error err;
  ASSERT_TRUE(read_telemetry(file, h, recs, err)) << err.to_string();
  EXPECT_EQ(h.written, 10u);
  ASSERT_EQ(recs.size(), 4u);
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(recs[k].sequence, 6 + k);
  EXPECT_EQ(recs.back().program_cycles, 1009);
  EXPECT_FALSE(read_telemetry(file.substr(0, file.size() - 1), h, recs, err));
  EXPECT_NE(err.to_string().find("truncated"), std::string::npos);
  std::string other = file;
  other[0] = 'X';
  EXPECT_FALSE(read_telemetry(other, h, recs, err));
  EXPECT_EQ(err.to_string(), "not a korevo telemetry file");
}

// Format 2 keeps the state registers; a format 1 file (64-byte records,
// from before them) still reads, its registers zero.
TEST(Telemetry, StateRegistersAreKeptAndFormatOneStillReads) {
  std::string file(telemetry_bytes(2), '\0');
  TelemetryRing ring(file.data(), 2, 400'000'000);
  TelemetryRecord r{};
  r.sequence = 7;
  r.end_us = 5;
  r.omega_q16 = -3;
  r.odometry_right = 11;
  r.state_q16[0] = kOne;
  r.state_q16[3] = -2 * kOne;
  r.last_omega_q16 = 5 * kOne;
  r.last_v_q16 = -kOne / 4;
  ring.append(r);
  TelemetryHeader h;
  std::vector<TelemetryRecord> recs;
  Error err;
  ASSERT_TRUE(read_telemetry(file, h, recs, err)) << err.to_string();
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].state_q16[0], kOne);
  EXPECT_EQ(recs[0].state_q16[3], -2 * kOne);
  EXPECT_EQ(recs[0].last_omega_q16, 5 * kOne);
  EXPECT_EQ(recs[0].last_v_q16, -kOne / 4);

  // The same record as an older format wrote it: its first `size` bytes
  // behind that format's magic (and, to be refused, the newest's size).
  auto older = [&](const char* magic, std::uint32_t size, std::uint32_t header_size) {
    std::string bytes(sizeof(TelemetryHeader) + 2 * std::size_t{size}, '\0');
    TelemetryHeader old = h;
    std::memcpy(old.magic, magic, sizeof old.magic);
    old.record_size = header_size;
    std::memcpy(bytes.data(), &old, sizeof old);
    std::memcpy(bytes.data() + sizeof old, &r, size);
    return bytes;
  };
  // Format 2: the first 80 bytes, no last outputs.
  ASSERT_TRUE(read_telemetry(older(kTelemetryMagicV2, kTelemetryRecordSizeV2, kTelemetryRecordSizeV2), h, recs, err))
      << err.to_string();
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].state_q16[3], -2 * kOne);
  EXPECT_EQ(recs[0].last_omega_q16, 0);
  EXPECT_EQ(recs[0].last_v_q16, 0);
  EXPECT_FALSE(read_telemetry(older(kTelemetryMagicV2, kTelemetryRecordSizeV2, sizeof(TelemetryRecord)), h, recs, err));
  EXPECT_EQ(err.message, "record size 88, expected 80 (format 2)");

  // Format 1: the first 64 bytes, no registers either.
  ASSERT_TRUE(read_telemetry(older(kTelemetryMagicV1, kTelemetryRecordSizeV1, kTelemetryRecordSizeV1), h, recs, err))
      << err.to_string();
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].sequence, 7u);
  EXPECT_EQ(recs[0].omega_q16, -3);
  EXPECT_EQ(recs[0].odometry_right, 11);
  EXPECT_EQ(recs[0].state_q16[0], 0);
  EXPECT_EQ(recs[0].state_q16[3], 0);
  EXPECT_FALSE(read_telemetry(older(kTelemetryMagicV1, kTelemetryRecordSizeV1, sizeof(TelemetryRecord)), h, recs, err));
  EXPECT_EQ(err.message, "record size 88, expected 64 (format 1)");
}

// What no robot run can write is refused with the record named: steps
// whose times run backwards, an unknown status, a count of records written
// beyond the slots over slots never written, a ring of no slots.
TEST(Telemetry, ImpossibleRecordsAreRefusedAndNamed) {
  auto ring_of = [](std::uint32_t capacity, std::uint32_t count, auto&& edit) {
    std::string file(telemetry_bytes(capacity), '\0');
    TelemetryRing ring(file.data(), capacity, 400'000'000);
    for (std::uint32_t k = 0; k < count; ++k) {
      TelemetryRecord r{};
      r.sequence = k;
      r.start_us = 1'000'000 + 33'333 * std::int64_t{k};
      r.end_us = r.start_us + 9'000;
      edit(k, r);
      ring.append(r);
    }
    return file;
  };
  TelemetryHeader h;
  std::vector<TelemetryRecord> recs;
  Error err;
  ASSERT_TRUE(read_telemetry(ring_of(8, 5, [](std::uint32_t, TelemetryRecord&) {}), h, recs, err)) << err.to_string();
  EXPECT_EQ(recs.size(), 5u);

  const std::string backwards = ring_of(8, 5, [](std::uint32_t k, TelemetryRecord& r) {
    if (k == 3) r.start_us -= 100'000, r.end_us = r.start_us + 9'000;
  });
  ASSERT_FALSE(read_telemetry(backwards, h, recs, err));
  EXPECT_NE(err.message.find("record 3: starts at 999999 us, before the record before it (1066666 us)"),
            std::string::npos)
      << err.message;

  const std::string unknown = ring_of(8, 5, [](std::uint32_t k, TelemetryRecord& r) {
    if (k == 2) r.status = 255;
  });
  ASSERT_FALSE(read_telemetry(unknown, h, recs, err));
  EXPECT_EQ(err.message, "record 2: unknown status 255 (0 to 5 are a step's)");

  // Five records written, but the header claims a billion (and 2^64 - 1)
  // over the three slots that were never written.
  for (const std::uint64_t claimed : {std::uint64_t{1'000'000'000}, ~std::uint64_t{0}}) {
    std::string inflated = ring_of(8, 5, [](std::uint32_t, TelemetryRecord&) {});
    TelemetryHeader forged;
    std::memcpy(&forged, inflated.data(), sizeof forged);
    forged.written = claimed;
    std::memcpy(inflated.data(), &forged, sizeof forged);
    ASSERT_FALSE(read_telemetry(inflated, h, recs, err));
    EXPECT_NE(
        err.message.find("never written, though the header counts " + std::to_string(claimed) + " records in 8 slots"),
        std::string::npos)
        << err.message;
  }
  // A ring that wrapped for real reads.
  ASSERT_TRUE(read_telemetry(ring_of(4, 10, [](std::uint32_t, TelemetryRecord&) {}), h, recs, err));

  std::string empty = ring_of(1, 0, [](std::uint32_t, TelemetryRecord&) {});
  TelemetryHeader none;
  std::memcpy(&none, empty.data(), sizeof none);
  none.capacity = 0;
  std::memcpy(empty.data(), &none, sizeof none);
  ASSERT_FALSE(read_telemetry(empty, h, recs, err));
  EXPECT_EQ(err.message, "the header's capacity is 0 records: a telemetry ring holds at least one");
}

// A controller step reports the registers its evaluation left.
TEST(Controller, ReportsTheStateRegisters) {
  auto interp = std::make_unique<Interpreter>(CostProfile{});
  std::vector<std::uint8_t> gray(16 * 12, 50);
  ASSERT_TRUE(interp->set_image(gray.data(), 16, 12, 16));
  LocalEvaluator local(*interp);
  Program p;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT (WRITE 2 (ADD (READ 2) 0.5)) 0)", p, err)) << err.to_string();
  hal::Frame f{};
  f.data = gray.data();
  f.width = 16;
  f.height = 12;
  f.bytes_per_line = 16;
  EXPECT_EQ(local.evaluate(p, f).state.reg[2], kOne / 2);
  EXPECT_EQ(local.evaluate(p, f).state.reg[2], kOne);
}

// What no robot run writes is refused before any reader subtracts or
// divides it (random records overflowed replay's and telemetry's sums).
TEST(Telemetry, ImpossibleClockRatesAndTimesAreRefused) {
  auto file_with = [](std::int32_t cpu_hz, std::int64_t start, std::int64_t end) {
    std::string file(telemetry_bytes(2), '\0');
    TelemetryRing ring(file.data(), 2, cpu_hz);
    TelemetryRecord r{};
    r.start_us = start;
    r.end_us = end;
    ring.append(r);
    return file;
  };
  TelemetryHeader h;
  std::vector<TelemetryRecord> recs;
  Error err;
  EXPECT_TRUE(read_telemetry(file_with(400'000'000, 10, 20), h, recs, err)) << err.to_string();
  EXPECT_FALSE(read_telemetry(file_with(0, 10, 20), h, recs, err));
  EXPECT_NE(err.to_string().find("clock rate 0 Hz"), std::string::npos);
  EXPECT_FALSE(read_telemetry(file_with(-5, 10, 20), h, recs, err));
  EXPECT_FALSE(read_telemetry(file_with(400'000'000, 20, 10), h, recs, err));
  EXPECT_NE(err.to_string().find("record 0"), std::string::npos);
  EXPECT_FALSE(read_telemetry(file_with(400'000'000, INT64_MIN, INT64_MAX), h, recs, err));
}

}  // namespace
}  // namespace korevo::controller
