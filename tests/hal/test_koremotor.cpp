// The KoreMotor driver against emulated KoreMotors on an emulated i2c-dev
// bus: probing, the start-up sequence, set-point writes, torn reads, NACKs
// with retries then a stop, error flags.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/emulated_kernel.hpp"
#include "korevo/config/config.hpp"
#include "robot_run.hpp"
#include "korevo/core/fixed.hpp"
#include "korevo/hal/koremotor.hpp"

namespace korevo::hal {
namespace {

struct MotorTest : ::testing::Test {
  test::EmulatedKernel k;
  KoreMotorSettings settings = robot::motor_settings(config::RobotDescription{});  // the KoreBot's
  test::EmulatedKernel::Motor& left() { return k.motors[0x0B]; }
  test::EmulatedKernel::Motor& right() { return k.motors[0x0C]; }
};

TEST_F(MotorTest, ProbesAndRunsTheStartUpSequence) {
  KoreMotors m(k, settings);
  ASSERT_TRUE(m.open()) << m.error().to_string();
  EXPECT_EQ(m.version(0), 0x4A);
  for (auto* mot : {&left(), &right()}) {
    EXPECT_EQ(mot->reg[kmot::kMode], kmot::kModeNormal);
    EXPECT_EQ(mot->reg[kmot::kControlType], kmot::kSpeedWithProfile);
    EXPECT_EQ(test::EmulatedKernel::reg16(*mot, kmot::kSpeedKp), 768);
    EXPECT_EQ(test::EmulatedKernel::reg16(*mot, kmot::kSpeedKi), 18);
    EXPECT_EQ(test::EmulatedKernel::reg16(*mot, kmot::kSampleTime), 1550);
    EXPECT_EQ(mot->reg[kmot::kMaxSpeed], 30);
    EXPECT_EQ(mot->reg[kmot::kAcceleration], 10);
    EXPECT_EQ(test::EmulatedKernel::set_point(*mot), 0);
  }
}

TEST_F(MotorTest, AMissingMotorIsNamed) {
  k.motors.erase(0x0C);
  KoreMotors m(k, settings);
  EXPECT_FALSE(m.open());
  EXPECT_NE(m.error().to_string().find("no KoreMotor answers at 0x0C (right motor)"), std::string::npos)
      << m.error().to_string();
}

TEST_F(MotorTest, SetPointsInSpeedUnitsWithTheRightSideInverted) {
  KoreMotors m(k, settings);
  ASSERT_TRUE(m.open());
  const int writes = left().writes;
  ASSERT_TRUE(m.set_wheel_speeds(kOne / 8, kOne / 4));  // 0.125 and 0.25 m/s
  EXPECT_EQ(test::EmulatedKernel::set_point(left()), 18000);
  EXPECT_EQ(test::EmulatedKernel::set_point(right()), -36000);
  EXPECT_EQ(left().writes - writes, 4);  // only the four set-point bytes
  // The emulated motor follows; odometry reads agree despite the motion.
  k.sleep_us(0);
  for (int i = 0; i < 200; ++i) {
    Odometry o;
    ASSERT_TRUE(m.read_odometry(o)) << m.error().to_string();
  }
  EXPECT_GT(left().speed, 1000);
  Odometry o;
  ASSERT_TRUE(m.read_odometry(o));
  EXPECT_GT(o.left, 0);
  EXPECT_GT(o.right, 0);  // inverted back: both wheels forward
}

TEST_F(MotorTest, TornReadsAreDetectedAndReadAgain) {
  settings.invert_right = false;
  KoreMotors m(k, settings);
  ASSERT_TRUE(m.open());
  ASSERT_TRUE(m.set_wheel_speeds(kOne / 4, kOne / 4));
  k.transfer_us = 2000;  // a slow bus: the position moves between byte reads
  for (int i = 0; i < 300; ++i) {
    const auto before = static_cast<std::int32_t>(std::floor(left().position));
    Odometry o;
    ASSERT_TRUE(m.read_odometry(o)) << m.error().to_string();
    const auto after = static_cast<std::int32_t>(std::floor(left().position));
    // A value the register held during the read, never a mix of bytes from
    // two moments (that would be off by a multiple of 256).
    EXPECT_GE(o.left, before) << i;
    EXPECT_LE(o.left, after) << i;
  }
  EXPECT_GT(m.stats().torn_reads, 0u);
}

TEST_F(MotorTest, NacksAreRetriedThenBothMotorsStop) {
  KoreMotors m(k, settings);
  ASSERT_TRUE(m.open());
  ASSERT_TRUE(m.set_wheel_speeds(kOne / 10, kOne / 10));
  k.nacks = 2;  // within the 3 attempts
  EXPECT_TRUE(m.set_wheel_speeds(kOne / 4, kOne / 4));
  EXPECT_EQ(m.stats().retried, 2u);
  EXPECT_EQ(test::EmulatedKernel::set_point(left()), 36000);
  // The right motor stops answering: the command fails and the left stops.
  k.nacks = 1;
  k.nack_forever = true;
  k.nack_address = 0x0C;
  EXPECT_FALSE(m.set_wheel_speeds(kOne / 10, kOne / 10));
  EXPECT_NE(m.error().to_string().find("0x0C failed 3 times"), std::string::npos) << m.error().to_string();
  EXPECT_EQ(test::EmulatedKernel::set_point(left()), 0);
}

TEST_F(MotorTest, ErrorFlagsAreReadKeptAndReset) {
  KoreMotors m(k, settings);
  ASSERT_TRUE(m.open());
  EXPECT_TRUE(m.check_errors());
  right().reg[kmot::kErrorFlags] = 0x04;  // blocked
  EXPECT_FALSE(m.check_errors());
  EXPECT_EQ(m.stats().last_error_flags[1], 0x04);
  EXPECT_EQ(right().reg[kmot::kErrorFlags], 0);
  EXPECT_TRUE(m.check_errors());
}

}  // namespace
}  // namespace korevo::hal
