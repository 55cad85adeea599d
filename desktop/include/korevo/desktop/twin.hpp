#pragma once
// The desktop twin as one value: the robot (from its description), the
// world's settings, the stage the camera sees, how a run is simulated (its
// length, the noise envelope) and the renderer. Every command, the evolver's
// evaluation, the assessment and the benchmarks build their runs from a Twin:
// a seeded scenario, a camera over its world, a simulation of the robot in
// it. Nothing else assembles a Simulation, so the robot, the world and the
// stage of a run cannot disagree. Copying a Twin is cheap (settings only).
#include <cstdint>
#include <memory>
#include <string>

#include "korevo/config/config.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/simulation.hpp"
#include "korevo/desktop/view_camera.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::desktop {

// The renderers a twin can see with (planar_camera.hpp, gl_camera.hpp).
inline constexpr const char* kPlanarCamera = "planar";  // ray-plane, fast
inline constexpr const char* kOsmesaCamera = "osmesa";  // rasterised with OSMesa

class Twin {
 public:
  // The KoreBot of configs/korebot.toml's defaults in the built-in paper
  // world, first stage, 20 s runs, planar camera.
  Twin() : Twin(config::RobotDescription{}, WorldConfig{}) {}
  // Throws std::invalid_argument for an unknown camera name.
  Twin(const config::RobotDescription& robot, const WorldConfig& world, Stage stage = Stage::Gray,
       const SimulationConfig& simulation = {}, std::string camera = kPlanarCamera);
  // A robot model of its own: the assessment's perturbed robot.
  Twin(const RobotModel& robot, const WorldConfig& world, Stage stage = Stage::Gray,
       const SimulationConfig& simulation = {}, std::string camera = kPlanarCamera);

  const RobotModel& robot() const { return robot_; }
  const WorldConfig& world() const { return world_; }
  Stage stage() const { return stage_; }
  const ViewSettings& view() const { return view_; }
  const SimulationConfig& simulation_config() const { return simulation_; }
  const std::string& camera_name() const { return camera_; }

  // The same twin with one thing changed.
  Twin at_stage(Stage stage) const;
  Twin in_scenario(ScenarioKind scenario) const;
  Twin with_simulation(const SimulationConfig& simulation) const;
  Twin with_robot(const RobotModel& robot) const;
  Twin with_camera(std::string camera) const;

  // Run `run` of `seed`: its own line and start, in this twin's world.
  Scenario scenario(std::uint64_t seed, int run) const;
  // This twin's renderer over a world (std::runtime_error when OSMesa cannot start).
  std::unique_ptr<ViewCamera> camera(const World& world) const;
  // The robot at the scenario's start, seen through `camera`; the simulation
  // keeps references to both.
  Simulation new_simulation(const Scenario& scenario, ViewCamera& camera) const;
  // The oracle's best on the scenario (desktop/run.hpp), through `camera`.
  RunResult oracle(const Scenario& scenario, ViewCamera& camera, std::unique_ptr<Simulation>* best = nullptr) const;

 private:
  RobotModel robot_;
  WorldConfig world_;
  Stage stage_;
  ViewSettings view_;
  SimulationConfig simulation_;
  std::string camera_;
};

}  // namespace korevo::desktop
