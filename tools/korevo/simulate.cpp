// korevo simulate: a program drives the simulated robot on seeded lines
// through the robot's own controller loop; prints each run's fitness beside
// the oracle's, and leaves the trajectory (CSV), a top view (PNG, like
// figure 6) and optionally the camera's view (an animated GIF).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/files/file_write.hpp"
#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/image_file.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/top_view.hpp"

namespace korevo::cli {
namespace {

// Passes frames through and adds each one the controller used (its Y plane)
// to an animated GIF.
class RecordingCamera final : public desktop::ViewCamera {
 public:
  RecordingCamera(desktop::ViewCamera& inner, const std::string& path, double fps) : inner_(inner) {
    const desktop::CameraGeometry& g = inner.geometry();
    Error err;
    if (!animation_.open(path, g.width, g.height, fps, err)) throw CommandError(err.to_string());
  }
  void finish() {
    Error err;
    if (!animation_.finish(err)) throw CommandError(err.to_string());
  }
  void render_yuv420(const desktop::Pose& pose, const desktop::ViewSettings& view, std::uint8_t* frame) override {
    inner_.render_yuv420(pose, view, frame);
    Error err;
    if (!animation_.add_frame(frame, err)) throw CommandError(err.to_string());
  }
  const desktop::CameraGeometry& geometry() const override { return inner_.geometry(); }

 private:
  desktop::ViewCamera& inner_;
  desktop::GrayAnimation animation_;
};

void write_csv(const std::string& path, const std::vector<desktop::TrajectoryPoint>& t) {
  std::string csv = "t_s,x_m,y_m,heading_rad,left_mps,right_mps,segment,distance_m\n";
  char line[200];
  for (const desktop::TrajectoryPoint& p : t) {
    std::snprintf(line, sizeof line, "%.3f,%.5f,%.5f,%.5f,%.4f,%.4f,%d,%.4f\n", p.t, p.x, p.y, p.heading, p.left_mps,
                  p.right_mps, p.segment, p.distance);
    csv += line;
  }
  write_file_or_throw(path, csv);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  struct Options {
    std::string program, config = config::kDefaultRobotPath, profile, out = "simulate-out";
    WorldOptions world;
    std::uint64_t seed = 1;
    int runs = 3;
    double seconds = 20;
    bool noise = false, video = false, food = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("simulate",
                         "Run a program on the simulated robot (the robot's controller loop, robot time from the cost "
                         "profile) on seeded lines; print each run's fitness beside the oracle's and write the "
                         "trajectories and top views");
  cmd->add_option("program", o->program, "program file (.kvp)")->required();
  cmd->add_option("--seed", o->seed, "seed of the lines, starts and noise")->capture_default_str();
  cmd->add_option("--runs", o->runs, "runs, each with its own line and start (the paper's q)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "test time of a run")->check(CLI::Range(0.1, 3600.0))->capture_default_str();
  o->world.declare(cmd, "gray", true);
  cmd->add_flag("--noise", o->noise, "Jakobi's noise envelope: motor gains, camera noise, pose jitter");
  cmd->add_flag("--food", o->food, "the food variant: each newly visited segment adds 0.1 s to the run");
  cmd->add_option("--config", o->config, "robot description")->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile (default: the robot description's)");
  cmd->add_option("--out", o->out,
                  "folder for run-K.csv (trajectory), run-K.png (top view) and run-K-oracle.png "
                  "(the oracle's top view)")
      ->capture_default_str();
  cmd->add_flag(
      "--video", o->video,
      "also write the camera frames the program saw, run-K-camera.gif (an animated GIF, every gray level kept)");
  cmd->callback([o] {
    const config::RobotSetup setup = load_setup_or_throw(o->config, o->profile);
    desktop::SimulationConfig sc;
    sc.seconds = o->seconds;
    sc.noise.enabled = o->noise;
    sc.food_seconds_per_segment = o->food ? 0.1 : 0.0;
    sc.record_trajectory = true;
    const desktop::Twin twin = o->world.twin(setup.robot, sc);
    const desktop::WorldConfig& world = twin.world();
    Program program;
    load_program_or_throw(o->program, program);
    warn_world_provenance(o->program, world);
    make_folder_or_throw(o->out);

    desktop::DesktopInterpreter interpreter(setup.profile);
    std::printf("program %s, %d runs of %.1f s, %s scenario, camera %s, background %s%s%s, profile %s, world %s\n",
                o->program.c_str(), o->runs, o->seconds, desktop::scenario_name(world.scenario),
                twin.camera_name().c_str(), o->world.background.c_str(), o->world.fog ? ", fog" : "",
                o->noise ? ", noise" : "", setup.profile_path.c_str(), desktop::world_hash(world).c_str());
    std::printf("%4s %8s %8s %8s %7s %7s %8s %8s %7s\n", "run", "line_m", "fitness", "oracle", "ratio", "frames",
                "path_m", "near_s", "collin");
    double sum = 0, sum_oracle = 0, sum_near = 0, sum_collinear = 0;
    ProgressLine progress("simulate", "runs");
    for (int k = 0; k < o->runs; ++k) {
      progress.update(k, o->runs);
      const desktop::Scenario sn = twin.scenario(o->seed, k);
      std::unique_ptr<desktop::ViewCamera> camera = twin.camera(sn.world);
      std::unique_ptr<RecordingCamera> recorder;
      desktop::ViewCamera* cam = camera.get();
      const std::string stem = o->out + "/run-" + std::to_string(k + 1);
      if (o->video)
        cam = (recorder = std::make_unique<RecordingCamera>(*camera, stem + "-camera.gif", twin.robot().fps)).get();
      desktop::Simulation sim = twin.new_simulation(sn, *cam);
      const desktop::RunResult r = desktop::run_program(sim, program, *interpreter);
      if (recorder) recorder->finish();
      std::unique_ptr<desktop::Simulation> oracle;
      const desktop::RunResult ro = twin.oracle(sn, *camera, &oracle);
      sum += r.fitness;
      sum_oracle += ro.fitness;
      progress.finish();
      std::printf("%4d %8.2f %8.3f %8.3f %6.0f%% %7u %8.2f %8.2f %7.3f\n", k + 1, sn.world.line.length(), r.fitness,
                  ro.fitness, ro.fitness > 0 ? 100 * r.fitness / ro.fitness : 0.0, r.frames_used, r.distance_m,
                  r.time_near_s, r.collinearity);
      sum_near += r.time_near_s / r.seconds;
      sum_collinear += r.collinearity * r.time_near_s / r.seconds;
      write_csv(stem + ".csv", sim.trajectory());
      write_csv(stem + "-oracle.csv", oracle->trajectory());
      Error err;
      if (!desktop::save_top_view(stem + ".png", sn.world, sim.visited(), sim.trajectory(), sn.start, 100, err) ||
          !desktop::save_top_view(stem + "-oracle.png", sn.world, oracle->visited(), oracle->trajectory(), sn.start,
                                  100, err))
        throw CommandError(err.to_string());
    }
    std::printf("mean fitness %.3f, oracle %.3f (%.0f%% of the oracle)\n", sum / o->runs, sum_oracle / o->runs,
                sum_oracle > 0 ? 100 * sum / sum_oracle : 0.0);
    std::printf("mean fitness terms: visited %.3f, near %.3f, collinearity %.3f\n", sum / o->runs, sum_near / o->runs,
                sum_collinear / o->runs);
    std::printf("wrote %s/run-K.csv, run-K.png, run-K-oracle.png%s\n", o->out.c_str(),
                o->video ? " and run-K-camera.gif" : "");
  });
}

}  // namespace korevo::cli
