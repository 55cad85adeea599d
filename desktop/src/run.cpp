#include "korevo/desktop/run.hpp"

#include <algorithm>
#include <cmath>

#include "korevo/controller/controller.hpp"
#include "korevo/hal/simulated_board.hpp"

namespace korevo::desktop {

std::uint64_t domain_seed(LineDomain domain, std::uint64_t seed) {
  constexpr std::uint64_t kLow = ~(std::uint64_t{3} << 62);
  return (Rng::derive(seed, 0xD0A1, static_cast<std::uint64_t>(domain)).next() & kLow) |
         (static_cast<std::uint64_t>(domain) << 62);
}

LineDomain seed_domain(std::uint64_t seed) { return static_cast<LineDomain>(seed >> 62); }

Scenario make_scenario(std::uint64_t seed, int run, const WorldConfig& config) {
  const std::uint64_t run_seed = Rng::derive(seed, static_cast<std::uint64_t>(run)).next();
  Rng start_rng = Rng::derive(run_seed, 2);
  const Pose start = random_start(start_rng, config);
  World world = generate_world(Rng::derive(run_seed, 1).next(), config, start);
  LineIndex index(world);
  return Scenario{run_seed, std::move(world), std::move(index), start};
}

hal::SimulatedCameraTiming camera_timing(const RobotModel& robot) {
  hal::SimulatedCameraTiming timing;
  timing.width = robot.camera.width;
  timing.height = robot.camera.height;
  timing.period_ns = 1'000'000'000 / robot.fps;
  timing.latency_ns = std::llround(robot.camera_latency_s * 1e9);
  return timing;
}

RunResult run_program(Simulation& sim, const Program& program, Interpreter& interpreter,
                      std::vector<controller::StepReport>* steps, bool forget_state) {
  hal::SimulatedBoard board(sim, camera_timing(sim.robot()));
  controller::ControllerConfig cc;
  cc.limits = sim.robot().limits;
  controller::LocalEvaluator local(interpreter);
  controller::Controller loop(board.board(), local, cc);
  interpreter.reset_state();  // every run starts with the state primitives' registers at zero
  while (!sim.finished()) {
    if (forget_state) interpreter.reset_state();
    const controller::StepReport r = loop.step(program);
    if (steps) steps->push_back(r);
  }
  return sim.result();
}

RunResult run_oracle(Simulation& sim, const OracleConfig& config) {
  const RobotModel& robot = sim.robot();
  const DriveLimits& limits = robot.limits;
  const std::vector<Vec2>& line = sim.index().polyline();
  const int last = static_cast<int>(line.size()) - 1;
  const double v_max = std::min(limits.max_wheel_speed, limits.max_forward_speed) / 65536.0;
  const double b = robot.wheelbase_m;
  // Cumulative length along the sampled line.
  std::vector<double> s(line.size(), 0.0);
  for (int i = 1; i <= last; ++i) s[i] = s[i - 1] + (line[i] - line[i - 1]).norm();
  int entry = -1;  // the sample to reach first; -1 once on the line
  if (config.entry >= 0)
    entry = static_cast<int>(std::lower_bound(s.begin(), s.end(), std::min(config.entry, 1.0) * s[last]) - s.begin());
  int direction = config.first_direction >= 0 ? 1 : -1;
  int spin = 0;      // turning on the spot: +1 left, -1 right
  int nearest = -1;  // the nearest sample, tracked along the line once found
  const std::int64_t period_ns = std::llround(config.control_period_s * 1e9);
  for (std::int64_t t = 0; !sim.finished(); t += period_ns) {
    sim.advance_to(t);
    const Pose p = sim.pose();
    const Vec2 here(p.x, p.y);
    int target;
    if (entry >= 0 && (line[entry] - here).norm() > config.lookahead_m) {
      target = entry;  // on the way to the entry point
    } else {
      entry = -1;
      // The nearest sample: everywhere at first, then near the last one.
      const int lo = nearest < 0 ? 0 : std::max(0, nearest - 64),
                hi = nearest < 0 ? last : std::min(last, nearest + 64);
      double best = 1e300;
      for (int i = lo; i <= hi; ++i) {
        const double dd = (line[i] - here).squaredNorm();
        if (dd < best) best = dd, nearest = i;
      }
      // At an end, turn back: the rest of the line lies the other way.
      const int end = direction > 0 ? last : 0;
      if (std::abs(s[end] - s[nearest]) < config.lookahead_m / 4 && (line[end] - here).norm() < 0.1)
        direction = -direction;
      target = nearest;
      while (target + direction >= 0 && target + direction <= last &&
             std::abs(s[target] - s[nearest]) < config.lookahead_m)
        target += direction;
    }
    // The target in the robot's frame; pure pursuit's curvature 2 y / L^2.
    const Vec2 rel = line[target] - here;
    const double fx = rel.x() * std::cos(p.heading) + rel.y() * std::sin(p.heading);
    const double fy = -rel.x() * std::sin(p.heading) + rel.y() * std::cos(p.heading);
    const double l2 = std::max(fx * fx + fy * fy, 1e-6);
    double left, right;
    if (fx < 0 && std::abs(fy) < std::sqrt(l2) * 0.9) {
      // Behind: turn on the spot towards it, keeping the side first chosen
      // (a target straight behind would otherwise flip it every tick).
      if (spin == 0) spin = fy >= 0 ? 1 : -1;
      left = -spin * v_max;
      right = spin * v_max;
    } else {
      spin = 0;
      const double k = 2 * fy / l2;
      left = 1 - k * b / 2;
      right = 1 + k * b / 2;
      const double scale = v_max / std::max(std::abs(left), std::abs(right));  // the faster wheel at top speed
      left *= scale;
      right *= scale;
    }
    sim.command_wheels_mps(left, right);
  }
  return sim.result();
}

}  // namespace korevo::desktop
