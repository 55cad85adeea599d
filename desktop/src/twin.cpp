#include "korevo/desktop/twin.hpp"

#include <stdexcept>
#include <utility>

#include "korevo/desktop/gl_camera.hpp"
#include "korevo/desktop/planar_camera.hpp"

namespace korevo::desktop {

Twin::Twin(const config::RobotDescription& robot, const WorldConfig& world, Stage stage,
           const SimulationConfig& simulation, std::string camera)
    : Twin(robot_model(robot), world, stage, simulation, std::move(camera)) {}

Twin::Twin(const RobotModel& robot, const WorldConfig& world, Stage stage, const SimulationConfig& simulation,
           std::string camera)
    : robot_(robot),
      world_(world),
      stage_(stage),
      view_(stage_view(world, stage)),
      simulation_(simulation),
      camera_(std::move(camera)) {
  if (camera_ != kPlanarCamera && camera_ != kOsmesaCamera)
    throw std::invalid_argument("unknown camera '" + camera_ + "' (planar or osmesa)");
}

Twin Twin::at_stage(Stage stage) const { return Twin(robot_, world_, stage, simulation_, camera_); }

Twin Twin::in_scenario(ScenarioKind scenario) const {
  WorldConfig w = world_;
  w.scenario = scenario;
  return Twin(robot_, w, stage_, simulation_, camera_);
}

Twin Twin::with_simulation(const SimulationConfig& simulation) const {
  return Twin(robot_, world_, stage_, simulation, camera_);
}

Twin Twin::with_robot(const RobotModel& robot) const { return Twin(robot, world_, stage_, simulation_, camera_); }

Twin Twin::with_camera(std::string camera) const {
  return Twin(robot_, world_, stage_, simulation_, std::move(camera));
}

Scenario Twin::scenario(std::uint64_t seed, int run) const { return make_scenario(seed, run, world_); }

std::unique_ptr<ViewCamera> Twin::camera(const World& world) const {
  const CameraGeometry& g = robot_.camera;
  if (camera_ == kPlanarCamera) return std::make_unique<PlanarCamera>(world, g);
  return std::make_unique<GlCamera>(make_osmesa_context(g.width, g.height), world, g);
}

Simulation Twin::new_simulation(const Scenario& sn, ViewCamera& camera) const {
  return Simulation(sn.index, camera, robot_, view_, simulation_, sn.start, sn.seed);
}

RunResult Twin::oracle(const Scenario& sn, ViewCamera& camera, std::unique_ptr<Simulation>* best) const {
  RunResult best_result;
  bool first = true;
  for (const double entry : {-1.0, 0.0, 0.25, 0.5, 0.75, 1.0})
    for (const int direction : {1, -1}) {
      auto sim = std::make_unique<Simulation>(sn.index, camera, robot_, view_, simulation_, sn.start, sn.seed);
      OracleConfig oc;
      oc.entry = entry;
      oc.first_direction = direction;
      const RunResult r = run_oracle(*sim, oc);
      if (first || r.visited > best_result.visited) {
        best_result = r;
        if (best) *best = std::move(sim);
      }
      first = false;
    }
  return best_result;
}

}  // namespace korevo::desktop
