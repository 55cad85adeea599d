#include "korevo/desktop/run.hpp"

#include <algorithm>
#include <cmath>

#include "korevo/controller/controller.hpp"
#include "korevo/hal/simulated_board.hpp"

namespace korevo::desktop {

Scenario make_scenario(std::uint64_t seed, int run, const WorldConfig& config) {
  const std::uint64_t run_seed = Rng::derive(seed, static_cast<std::uint64_t>(run)).next();
  World world = generate_world(Rng::derive(run_seed, 1).next(), config);
  LineIndex index(world);
  Rng start_rng = Rng::derive(run_seed, 2);
  return Scenario{run_seed, std::move(world), std::move(index), random_start(start_rng)};
}

RunResult run_program(Simulation& sim, const Program& program, Interpreter& interpreter, const RobotModel& robot,
                      const DriveLimits& limits) {
  hal::SimulatedCameraTiming timing;
  timing.width = robot.camera.width;
  timing.height = robot.camera.height;
  timing.period_ns = 1'000'000'000 / robot.fps;
  timing.latency_ns = std::llround(robot.camera_latency_s * 1e9);
  hal::SimulatedBoard board(sim, timing);
  controller::ControllerConfig cc;
  cc.limits = limits;
  controller::Controller loop(board.board(), interpreter, cc);
  while (!sim.finished()) loop.step(program);
  return sim.result();
}

RunResult run_oracle(Simulation& sim, const LineIndex& index, const RobotModel& robot, const DriveLimits& limits,
                     const OracleConfig& config) {
  const std::vector<Vec2>& line = index.polyline();
  const int last = static_cast<int>(line.size()) - 1;
  const double v_max = std::min(limits.max_wheel_speed, limits.max_forward_speed) / 65536.0;
  const double b = robot.wheelbase_m;
  // Cumulative length along the sampled line.
  std::vector<double> s(line.size(), 0.0);
  for (int i = 1; i <= last; ++i) s[i] = s[i - 1] + (line[i] - line[i - 1]).norm();
  // Drive towards the end with more line left from the start's nearest point.
  int direction = 0;
  const std::int64_t period_ns = std::llround(config.control_period_s * 1e9);
  for (std::int64_t t = 0; !sim.finished(); t += period_ns) {
    sim.advance_to(t);
    const Pose p = sim.pose();
    const LineDistance d = index.nearest_exhaustive(p.x, p.y);
    // The nearest sample of the line (within the nearest segment's points).
    int nearest = 0;
    double best = 1e300;
    const int per = index.points_per_segment();
    for (int i = d.segment * per; i <= std::min(last, (d.segment + 1) * per); ++i) {
      const double dd = (line[i] - Vec2(p.x, p.y)).squaredNorm();
      if (dd < best) best = dd, nearest = i;
    }
    if (direction == 0) direction = s[last] - s[nearest] >= s[nearest] ? 1 : -1;
    int target = nearest;
    while (target > 0 && target < last && std::abs(s[target] - s[nearest]) < config.lookahead_m) target += direction;
    // The target in the robot's frame; pure pursuit's curvature 2 y / L^2.
    const Vec2 rel = line[target] - Vec2(p.x, p.y);
    const double fx = rel.x() * std::cos(p.heading) + rel.y() * std::sin(p.heading);
    const double fy = -rel.x() * std::sin(p.heading) + rel.y() * std::cos(p.heading);
    const double l2 = std::max(fx * fx + fy * fy, 1e-6);
    double left, right;
    if (fx < 0 && std::abs(fy) < std::sqrt(l2) * 0.9) {  // behind: turn on the spot towards it
      left = fy > 0 ? -v_max : v_max;
      right = -left;
    } else {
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
