// The simulator's models against what they model: the motor's step response,
// the differential drive against equation 3's geometry, the fitness rule on
// hand-made paths, the food variant and the noise envelope.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/line_index.hpp"
#include "korevo/desktop/motor_model.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/simulation.hpp"
#include "test_worlds.hpp"

namespace korevo::desktop {
namespace {

constexpr double kStep = 0.002;
constexpr std::int64_t kStepNs = 2'000'000;

// Steps a motor from t = 0 with one command and returns its speed each step.
std::vector<double> step_response(const MotorParameters& p, double command, int steps) {
  MotorModel m(p, kStep);
  m.command(0, command);
  std::vector<double> v;
  for (int k = 1; k <= steps; ++k) {
    m.step(k * kStepNs);
    v.push_back(m.speed());
  }
  return v;
}

// The robot description holds every default: the model's own defaults are
// the description's, and a description's values reach the model.
TEST(RobotModel, DefaultsAreTheRobotDescriptions) {
  const RobotModel a;
  const RobotModel b = robot_model(config::RobotDescription{});
  EXPECT_EQ(a.wheelbase_m, b.wheelbase_m);
  EXPECT_EQ(a.length_m, b.length_m);
  EXPECT_EQ(a.width_m, b.width_m);
  EXPECT_EQ(a.counts_per_m, b.counts_per_m);
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.camera_latency_s, b.camera_latency_s);
  EXPECT_EQ(a.motors.lag_s, b.motors.lag_s);
  EXPECT_EQ(a.motors.acceleration_mps2, b.motors.acceleration_mps2);
  EXPECT_EQ(a.motors.max_speed_mps, b.motors.max_speed_mps);
  EXPECT_EQ(a.motors.latency_s, b.motors.latency_s);
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  EXPECT_EQ(a.camera.height_m, b.camera.height_m);
  EXPECT_EQ(a.camera.tilt_deg, b.camera.tilt_deg);
  EXPECT_EQ(a.camera.hfov_deg, b.camera.hfov_deg);
  EXPECT_EQ(a.limits.wheelbase, b.limits.wheelbase);
  EXPECT_EQ(a.limits.max_wheel_speed, b.limits.max_wheel_speed);
  config::RobotDescription d;
  d.wheelbase_m = 0.2;
  d.max_angular_speed_radps = 2;
  d.camera.tilt_deg = 20;
  d.motors.lag_s = 0.1;
  const RobotModel c = robot_model(d);
  EXPECT_EQ(c.wheelbase_m, 0.2);
  EXPECT_EQ(c.limits.wheelbase, d.drive_limits().wheelbase);
  EXPECT_EQ(c.limits.max_angular_speed, d.drive_limits().max_angular_speed);
  EXPECT_EQ(c.camera.tilt_deg, 20);
  EXPECT_EQ(c.motors.lag_s, 0.1);
}

TEST(MotorModel, PureLagReachesTwoThirdsAfterOneTimeConstant) {
  MotorParameters p;
  p.lag_s = 0.05;
  p.acceleration_mps2 = 1e6;  // no profile limit
  p.latency_s = 0;
  const std::vector<double> v = step_response(p, 0.2, 200);
  // 25 steps of 2 ms = one time constant: 1 - 1/e of the way.
  EXPECT_NEAR(v[24], 0.2 * (1 - std::exp(-1.0)), 1e-9);
  EXPECT_NEAR(v[199], 0.2, 1e-4);
  for (std::size_t k = 1; k < v.size(); ++k) EXPECT_GE(v[k], v[k - 1]);  // no overshoot, monotone
}

TEST(MotorModel, AccelerationLimitMakesARamp) {
  MotorParameters p;
  p.lag_s = 0;  // the set point at once, but for the profile
  p.acceleration_mps2 = 1.0;
  p.latency_s = 0;
  const std::vector<double> v = step_response(p, 0.2, 150);
  EXPECT_NEAR(v[49], 0.1, 1e-12);  // 0.1 s at 1 m/s^2
  EXPECT_NEAR(v[99], 0.2, 1e-12);  // reached after 0.2 s
  EXPECT_NEAR(v[149], 0.2, 1e-12);
  for (std::size_t k = 1; k < v.size(); ++k) EXPECT_LE(v[k] - v[k - 1], 1.0 * kStep + 1e-15);
}

TEST(MotorModel, LatencyDelaysTheCommand) {
  MotorParameters p;
  p.latency_s = 0.010;
  const std::vector<double> v = step_response(p, 0.2, 20);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(v[k], 0.0) << "step " << k;  // until 10 ms
  EXPECT_GT(v[5], 0.0);
}

TEST(MotorModel, SetPointAndSpeedSaturate) {
  MotorParameters p;
  p.max_speed_mps = 0.3;
  p.latency_s = 0;
  const std::vector<double> v = step_response(p, 5.0, 1000);
  EXPECT_NEAR(v.back(), 0.3, 1e-9);
  for (double s : v) EXPECT_LE(s, 0.3);
  const std::vector<double> back = step_response(p, -5.0, 1000);
  EXPECT_NEAR(back.back(), -0.3, 1e-9);
}

// A camera that is never looked at by these tests' drivers.
class FlatCamera final : public ViewCamera {
 public:
  void render_yuv420(const Pose&, const ViewSettings&, std::uint8_t* frame) override {
    std::fill(frame, frame + yuv420_bytes(g_.width, g_.height, g_.width), std::uint8_t{128});
  }
  const CameraGeometry& geometry() const override { return g_; }

 private:
  CameraGeometry g_;
};

// An ideal robot: wheels follow their set points at once.
RobotModel ideal_robot() {
  RobotModel r;
  r.motors.lag_s = 0;
  r.motors.acceleration_mps2 = 1e9;
  r.motors.latency_s = 0;
  r.motors.max_speed_mps = 1.0;
  return r;
}

// Drives constant wheel speeds from `start` for `seconds`.
RunResult drive(const LineIndex& index, const Pose& start, double left, double right, double seconds,
                Pose* end = nullptr, SimulationConfig config = {}) {
  FlatCamera camera;
  config.seconds = seconds;
  Simulation sim(index, camera, ideal_robot(), {}, config, start, 1);
  sim.command_wheels_mps(left, right);
  while (!sim.finished()) sim.advance_to(sim.end_ns() + kStepNs);  // with food the end moves on
  if (end) *end = sim.pose();
  return sim.result();
}

TEST(Kinematics, ConstantWheelSpeedsDriveTheCircleOfEquationThree) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  // v_l = V - omega B / 2, v_r = V + omega B / 2 with V = 0.2, omega = 1.
  const double b = ideal_robot().wheelbase_m, v = 0.2, omega = 1.0;
  Pose end;
  const double t = 2.0;
  drive(index, Pose{0, -1, 0}, v - omega * b / 2, v + omega * b / 2, t, &end);
  // The circle of radius V / omega through the start, heading east, turning left.
  const double r = v / omega;
  EXPECT_NEAR(end.x, r * std::sin(omega * t), 1e-6);
  EXPECT_NEAR(end.y, -1 + r * (1 - std::cos(omega * t)), 1e-6);
  EXPECT_NEAR(end.heading, omega * t, 1e-9);
}

TEST(Fitness, StraightThroughTheLineVisitsOneSegment) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  // North across the line at x = 0.01 (inside segment 100).
  const RunResult r = drive(index, Pose{0.01, -1, M_PI / 2}, 0.3, 0.3, 6.0);
  EXPECT_EQ(r.visited, 1);
  EXPECT_NEAR(r.time_near_s, 0.2 / 0.3, 0.01);  // 20 cm of path within 10 cm of the line
}

TEST(Fitness, AlongTheLineVisitsEverySegmentPassed) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  // East along the line from x = -1.51 (segment 24) for 10 s at 0.3 m/s: to
  // x = 1.49 (segment 174), 151 segments.
  const RunResult r = drive(index, Pose{-1.51, 0, 0}, 0.3, 0.3, 10.0);
  EXPECT_EQ(r.visited, 151);
  EXPECT_NEAR(r.fitness, 151 / 200.0, 1e-12);
  EXPECT_NEAR(r.collinearity, 1.0, 1e-9);
}

TEST(Fitness, ParallelAtNineCentimetresCountsAtElevenItDoesNot) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  EXPECT_EQ(drive(index, Pose{-1.51, 0.09, 0}, 0.3, 0.3, 10.0).visited, 151);
  EXPECT_EQ(drive(index, Pose{-1.51, -0.09, 0}, 0.3, 0.3, 10.0).visited, 151);
  EXPECT_EQ(drive(index, Pose{-1.5, 0.11, 0}, 0.3, 0.3, 10.0).visited, 0);
  EXPECT_EQ(drive(index, Pose{-1.5, -0.11, 0}, 0.3, 0.3, 10.0).visited, 0);
}

TEST(Fitness, IndexAgreesWithExhaustiveSearchNearARealLine) {
  const World w = generate_world(7);
  const LineIndex index(w);
  Rng rng(5);
  int near = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = -2.5 + 5 * rng.unit(), y = -2.5 + 5 * rng.unit();
    const LineDistance fast = index.nearest(x, y), full = index.nearest_exhaustive(x, y);
    if (full.distance <= index.reach()) {
      ++near;
      ASSERT_EQ(fast.segment, full.segment) << x << "," << y;
      ASSERT_DOUBLE_EQ(fast.distance, full.distance);
    } else {
      ASSERT_EQ(fast.segment, -1);
    }
  }
  EXPECT_GT(near, 100);
}

// The nearest point by its definition: every piece, its parameter clamped
// after the division. The index's search skips divisions the clamp decides
// and must give the same doubles, at random points, at the pieces' ends and
// on the pieces' normals through their ends (where the parameter is 0 or 1).
TEST(Fitness, TheNearestPointIsItsDefinitionBitForBit) {
  const World w = generate_world(7);
  const LineIndex index(w);
  const std::vector<Vec2>& line = index.polyline();
  auto definition = [&](const Vec2& p) {
    double best = 1e300;
    std::size_t piece = 0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Vec2 ab = line[i + 1] - line[i];
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - line[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d2 = (line[i] + t * ab - p).squaredNorm();
      if (d2 < best) {
        best = d2;
        piece = i;
      }
    }
    LineDistance d;
    d.segment = static_cast<int>(piece) / index.points_per_segment();
    d.distance = std::sqrt(best);
    const Vec2 dir = (line[piece + 1] - line[piece]).normalized();
    d.tangent_x = dir.x();
    d.tangent_y = dir.y();
    return d;
  };
  std::vector<Vec2> points;
  Rng rng(9);
  for (int k = 0; k < 3000; ++k) points.emplace_back(-2.5 + 5 * rng.unit(), -2.5 + 5 * rng.unit());
  for (std::size_t i = 0; i + 1 < line.size(); i += 3) {
    const Vec2 ab = line[i + 1] - line[i], normal(-ab.y(), ab.x());
    points.push_back(line[i]);
    points.push_back(line[i] + 0.5 * normal);
    points.push_back(line[i + 1] - 0.25 * normal);
    points.push_back(line[i] + 0.5 * ab + 0.1 * normal);
  }
  for (const Vec2& p : points) {
    const LineDistance got = index.nearest_exhaustive(p.x(), p.y()), want = definition(p);
    ASSERT_EQ(got.segment, want.segment) << p.transpose();
    ASSERT_EQ(got.distance, want.distance) << p.transpose();
    ASSERT_EQ(got.tangent_x, want.tangent_x) << p.transpose();
    ASSERT_EQ(got.tangent_y, want.tangent_y) << p.transpose();
  }
}

TEST(Fitness, FoodExtendsTheRunForEachNewSegment) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  SimulationConfig food;
  food.food_seconds_per_segment = 0.05;
  // 0.6 m from x = -1.51: segments 24 to 54.
  const RunResult plain = drive(index, Pose{-1.51, 0, 0}, 0.3, 0.3, 2.0);
  const RunResult fed = drive(index, Pose{-1.51, 0, 0}, 0.3, 0.3, 2.0, nullptr, food);
  EXPECT_EQ(plain.visited, 31);
  EXPECT_GT(fed.visited, plain.visited);
  // The run lasts its 2 s plus 0.05 s for each segment found; a 2 cm segment
  // takes 1/15 s and earns 0.05 s, so the run goes on to about 2 / (1 - 0.75) s.
  EXPECT_NEAR(fed.seconds, 2.0 + 0.05 * fed.visited, kStep);
  EXPECT_NEAR(fed.seconds, 8.0, 0.25);
  // Off the line nothing is found and the run ends on time.
  EXPECT_NEAR(drive(index, Pose{-1.5, 0.5, 0}, 0.3, 0.3, 2.0, nullptr, food).seconds, 2.0, 1e-9);
}

TEST(Noise, DeterministicFromTheSeedAndOffByDefault) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  FlatCamera camera;
  auto run = [&](bool noise, std::uint64_t seed) {
    SimulationConfig c;
    c.seconds = 3;
    c.noise.enabled = noise;
    Simulation sim(index, camera, RobotModel{}, {}, c, Pose{-1, 0, 0}, seed);
    sim.command_wheels_mps(0.2, 0.2);
    sim.advance_to(sim.end_ns());
    return sim.pose();
  };
  const Pose quiet = run(false, 1), quiet2 = run(false, 2);
  EXPECT_EQ(quiet.x, quiet2.x);  // without noise the seed does not matter
  EXPECT_EQ(quiet.heading, 0.0);
  const Pose a = run(true, 1), b = run(true, 1), c = run(true, 2);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.heading, b.heading);
  EXPECT_NE(a.heading, c.heading);
  EXPECT_NE(a.heading, 0.0);  // unequal wheel gains turn the robot
}

TEST(Noise, CameraNoiseIsPerFrameAndBounded) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  FlatCamera camera;
  SimulationConfig c;
  c.noise.enabled = true;
  ViewSettings view;
  view.camera_noise_sd = 2.0;
  Simulation sim(index, camera, RobotModel{}, view, c, Pose{}, 9);
  const std::size_t bytes = yuv420_bytes(160, 120, 160);
  std::vector<std::uint8_t> f0(bytes), f1(bytes), f0_again(bytes);
  sim.capture(0);
  sim.capture(1);
  sim.render(0, f0.data());
  sim.render(1, f1.data());
  sim.render(0, f0_again.data());
  EXPECT_EQ(f0, f0_again);
  EXPECT_NE(f0, f1);
  double sum2 = 0;
  for (int i = 0; i < 160 * 120; ++i) sum2 += (f0[i] - 128.0) * (f0[i] - 128.0);
  EXPECT_NEAR(std::sqrt(sum2 / (160 * 120)), view.camera_noise_sd, 0.3);
}

// With a spread, each run (seed) has its own camera noise level, from none
// to twice the world's; without, every run has the world's.
TEST(Noise, ASpreadGivesEachRunItsOwnCameraNoiseLevel) {
  const World w = test::straight_line_world();
  const LineIndex index(w);
  FlatCamera camera;
  ViewSettings view;
  view.camera_noise_sd = 2.0;
  auto measured_sd = [&](double spread, std::uint64_t seed) {
    SimulationConfig c;
    c.noise.enabled = true;
    c.noise.camera_sd_run_spread = spread;
    Simulation sim(index, camera, RobotModel{}, view, c, Pose{}, seed);
    std::vector<std::uint8_t> f(yuv420_bytes(160, 120, 160));
    sim.capture(0);
    sim.render(0, f.data());
    double sum2 = 0;
    for (int i = 0; i < 160 * 120; ++i) sum2 += (f[i] - 128.0) * (f[i] - 128.0);
    return std::sqrt(sum2 / (160 * 120));
  };
  double lo = 1e9, hi = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    EXPECT_NEAR(measured_sd(0.0, seed), 2.0, 0.3) << "seed " << seed;
    const double sd = measured_sd(1.0, seed);
    EXPECT_LE(sd, 4.3) << "seed " << seed;
    lo = std::min(lo, sd);
    hi = std::max(hi, sd);
  }
  EXPECT_LT(lo, 1.0);                                   // some runs nearly clean
  EXPECT_GT(hi, 3.0);                                   // some nearly twice as noisy
  EXPECT_EQ(measured_sd(1.0, 7), measured_sd(1.0, 7));  // a function of the run's seed
}

// The definition the vectorised loop must keep, pixel by pixel, as it was
// first written: four pixels a draw, two bytes a pixel.
void camera_noise_by_definition(std::uint8_t* luma, int pixels, int scale_q8, Rng& rng) {
  for (int i = 0; i < pixels; i += 4) {
    std::uint64_t bits = rng.next();
    for (int j = 0; j < 4 && i + j < pixels; ++j, bits >>= 16) {
      const int tri = static_cast<int>(bits & 0xFF) + static_cast<int>((bits >> 8) & 0xFF) - 255;
      const int y = luma[i + j] + ((tri * scale_q8 + (tri >= 0 ? 128 : -128)) / 256);
      luma[i + j] = static_cast<std::uint8_t>(std::clamp(y, 16, 235));
    }
  }
}

TEST(Noise, CameraNoiseKeepsItsDefinitionBitForBit) {
  // Pixel counts that end inside a draw and inside a block, and that split
  // into four lanes of draws evenly or not (63 draws and fewer: one lane);
  // scales from none to one that saturates most pixels; every input level.
  for (const int pixels : {1, 3, 249, 255, 257, 263, 1023, 2001, 160 * 120, 80 * 60 + 2}) {
    for (const int scale_q8 : {0, 1, 5, 127, 128, 300, 4000}) {
      std::vector<std::uint8_t> a(static_cast<std::size_t>(pixels));
      for (int i = 0; i < pixels; ++i) a[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i * 37);
      std::vector<std::uint8_t> b = a;
      Rng ra(static_cast<std::uint64_t>(pixels * 31 + scale_q8)), rb = ra;
      add_camera_noise(a.data(), pixels, scale_q8, ra);
      camera_noise_by_definition(b.data(), pixels, scale_q8, rb);
      ASSERT_EQ(a, b) << pixels << " pixels, scale " << scale_q8;
      EXPECT_EQ(ra.next(), rb.next()) << "the same number of draws";
    }
  }
}

}  // namespace
}  // namespace korevo::desktop
