// korevo replay: a robot run's telemetry beside a simulated run of the same
// program from the same start. Plots the odometry path, the commands and the
// per-frame step times (measured on the robot, and predicted by the twin),
// so a user sees where robot and twin part.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/controller/telemetry.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/hal/motors.hpp"
#include "plot.hpp"

namespace korevo::cli {
namespace {

struct Series {
  double t_s, x, y, heading, omega, v, step_us, predicted_us;
  std::int32_t state_q16[kStateRegisters];  // the state primitives' registers after the step
  std::int32_t last_omega_q16, last_v_q16;  // what LASTOMEGA and LASTV read in the next step
};

template <typename Registers>
void copy_state(const Registers& from, std::int32_t* to) {
  for (int k = 0; k < kStateRegisters; ++k) to[k] = from[k];
}

}  // namespace

void add_replay_command(CLI::App& app) {
  struct Options {
    std::string telemetry, program, config = config::kDefaultRobotPath, profile, out = "replay-out";
    WorldOptions world;
    std::uint64_t seed = 1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Set a robot run's telemetry (korevo-robot run --telemetry) beside a simulated run of the same "
      "program from the same start: odometry path, commands, measured and predicted step times");
  cmd->add_option("telemetry", o->telemetry, "telemetry file of the robot run")->required();
  cmd->add_option("--program", o->program, "the program the robot ran: simulate it too");
  cmd->add_option("--seed", o->seed, "seed of the simulated line and start (the robot's start is placed there)")
      ->capture_default_str();
  o->world.declare(cmd, "black");
  cmd->add_option("--config", o->config, "robot description")->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile of the prediction (default: the robot description's)");
  cmd->add_option("--out", o->out, "folder for robot.csv, twin.csv, replay.gp and replay.png")->capture_default_str();
  cmd->callback([o] {
    const config::RobotSetup setup = load_setup_or_throw(o->config, o->profile);
    controller::TelemetryHeader h;
    std::vector<controller::TelemetryRecord> recs;
    read_telemetry_or_throw(o->telemetry, h, recs);
    if (recs.size() < 2) throw CommandError(o->telemetry + ": fewer than 2 records");
    make_folder_or_throw(o->out);

    const desktop::Twin desktop_twin = o->world.twin(setup.robot);
    const desktop::RobotModel& robot = desktop_twin.robot();
    const desktop::Scenario sn = desktop_twin.scenario(o->seed, 0);
    const desktop::Pose start = o->program.empty() ? desktop::Pose{} : sn.start;
    const CostProfile& cost = setup.profile;
    const std::int64_t pixels = std::int64_t{robot.camera.width} * robot.camera.height;
    // The robot: odometry integrated from the position registers (midpoint rule).
    std::vector<Series> robot_series;
    double x = start.x, y = start.y, heading = start.heading;
    for (std::size_t i = 0; i < recs.size(); ++i) {
      const controller::TelemetryRecord& r = recs[i];
      if (i > 0) {
        const double dl = hal::counts_delta(r.odometry_left, recs[i - 1].odometry_left) / robot.counts_per_m;
        const double dr = hal::counts_delta(r.odometry_right, recs[i - 1].odometry_right) / robot.counts_per_m;
        const double dh = (dr - dl) / robot.wheelbase_m, ds = (dl + dr) / 2;
        x += ds * std::cos(heading + dh / 2);
        y += ds * std::sin(heading + dh / 2);
        heading += dh;
      }
      const double predicted =
          static_cast<double>(r.program_cycles + cost.frame_readout.cycles(pixels) + cost.loop_overhead_cycles) * 1e6 /
              cost.cpu_hz +
          cost.motor_command_us;
      robot_series.push_back({static_cast<double>(r.start_us - recs[0].start_us) * 1e-6,
                              x,
                              y,
                              heading,
                              r.omega_q16 / 65536.0,
                              r.v_q16 / 65536.0,
                              static_cast<double>(r.end_us - r.start_us),
                              predicted,
                              {},
                              r.last_omega_q16,
                              r.last_v_q16});
      copy_state(r.state_q16, robot_series.back().state_q16);
    }
    const double span = robot_series.back().t_s;
    auto write = [&](const std::string& name, const std::vector<Series>& s) {
      std::string c =
          "t_s,x_m,y_m,heading_rad,omega,v,step_us,predicted_us,state0,state1,state2,state3,last_omega,last_v\n";
      char line[384];
      for (const Series& p : s) {
        std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.1f,%.1f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
                      p.t_s, p.x, p.y, p.heading, p.omega, p.v, p.step_us, p.predicted_us, p.state_q16[0] / 65536.0,
                      p.state_q16[1] / 65536.0, p.state_q16[2] / 65536.0, p.state_q16[3] / 65536.0,
                      p.last_omega_q16 / 65536.0, p.last_v_q16 / 65536.0);
        c += line;
      }
      write_file_or_throw(o->out + "/" + name, c);
    };
    write("robot.csv", robot_series);
    double measured = 0, predicted = 0, ape = 0;
    for (const Series& p : robot_series) {
      measured += p.step_us, predicted += p.predicted_us;
      ape += p.step_us > 0 ? std::abs(p.predicted_us - p.step_us) / p.step_us : 0;
    }
    const double n = static_cast<double>(robot_series.size());
    std::printf(
        "robot: %zu steps over %.2f s; step %.0f us measured, %.0f us predicted from its cycles (mean "
        "absolute error %.1f%%)\n",
        recs.size(), span, measured / n, predicted / n, 100 * ape / n);
    // The state primitives' registers (robot.csv and twin.csv have them all).
    bool stateful = false;
    for (const Series& p : robot_series)
      for (const std::int32_t r : p.state_q16) stateful = stateful || r != 0;
    if (stateful) {
      const Series& last = robot_series.back();
      std::printf("robot: state registers at the last step %.4f %.4f %.4f %.4f\n", last.state_q16[0] / 65536.0,
                  last.state_q16[1] / 65536.0, last.state_q16[2] / 65536.0, last.state_q16[3] / 65536.0);
    }

    bool twin = false;
    if (!o->program.empty()) {
      Program program;
      load_program_or_throw(o->program, program);
      desktop::SimulationConfig sc;
      sc.seconds = std::max(span, 0.1);
      sc.record_trajectory = true;
      const desktop::Twin as_long = desktop_twin.with_simulation(sc);
      auto camera = as_long.camera(sn.world);
      desktop::Simulation sim = as_long.new_simulation(sn, *camera);
      auto interp = std::make_unique<Interpreter>(setup.profile);
      std::vector<controller::StepReport> steps;
      desktop::run_program(sim, program, *interp, &steps);
      std::vector<Series> twin_series;
      const auto& path = sim.trajectory();
      std::size_t k = 0;
      for (const controller::StepReport& s : steps) {
        const double t = static_cast<double>(s.start_us - steps.front().start_us) * 1e-6;
        while (k + 1 < path.size() && path[k + 1].t <= static_cast<double>(s.start_us) * 1e-6) ++k;
        const desktop::TrajectoryPoint& p = path.empty() ? desktop::TrajectoryPoint{} : path[k];
        twin_series.push_back({t,
                               p.x,
                               p.y,
                               p.heading,
                               s.command.omega / 65536.0,
                               s.command.v / 65536.0,
                               static_cast<double>(s.end_us - s.start_us),
                               static_cast<double>(s.end_us - s.start_us),
                               {},
                               s.state.last_omega,
                               s.state.last_v});
        copy_state(s.state.reg, twin_series.back().state_q16);
      }
      write("twin.csv", twin_series);
      // Where they part: the first robot step whose command is far from the
      // twin's at the same time.
      const double tol_w = 0.1 * setup.robot.max_angular_speed_radps, tol_v = 0.1 * setup.robot.max_forward_speed_mps;
      double parted = -1, diff_w = 0;
      std::size_t j = 0;
      for (const Series& p : robot_series) {
        while (j + 1 < twin_series.size() && twin_series[j + 1].t_s <= p.t_s) ++j;
        if (twin_series.empty()) break;
        const double dw = std::abs(p.omega - twin_series[j].omega), dv = std::abs(p.v - twin_series[j].v);
        diff_w += dw;
        if (parted < 0 && (dw > tol_w || dv > tol_v)) parted = p.t_s;
      }
      double twin_step = 0;
      for (const Series& p : twin_series) twin_step += p.step_us;
      std::printf("twin: %zu steps; step %.0f us; mean |omega difference| %.3f rad/s; ", twin_series.size(),
                  twin_series.empty() ? 0.0 : twin_step / static_cast<double>(twin_series.size()), diff_w / n);
      if (parted >= 0)
        std::printf("the commands part at %.2f s\n", parted);
      else
        std::printf("the commands stay within 10%% of the limits throughout\n");
      twin = true;
    }
    {
      std::ostringstream g;
      g << "# korevo replay: the robot run (robot.csv) beside the twin (twin.csv); rerun with gnuplot replay.gp\n"
        << plot_preamble("replay.png")
        << "set datafile separator ','\nset terminal pngcairo size 900,1200 font ',10'\nset output outfile\n"
           "set multiplot layout 3,1 title 'korevo replay: "
        << std::filesystem::path(o->telemetry).filename().string()
        << "'\nset grid\nset key left top\n"
           "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n"
           "plot 'robot.csv' every ::1 using 2:3 with lines lw 2 title 'robot (odometry)'"
        << (twin ? ", 'twin.csv' every ::1 using 2:3 with lines lw 2 title 'twin'" : "")
        << "\nset size noratio\nset xlabel 'time (s)'\nset ylabel 'omega (rad/s), V (m/s x 10)'\n"
           "plot 'robot.csv' every ::1 using 1:5 with steps title 'robot omega', '' every ::1 using 1:($6*10) with "
           "steps title 'robot V'"
        << (twin ? ", 'twin.csv' every ::1 using 1:5 with steps title 'twin omega', '' every ::1 using 1:($6*10) "
                   "with steps title 'twin V'"
                 : "")
        << "\nset ylabel 'step time (us)'\n"
           "plot 'robot.csv' every ::1 using 1:7 with points pt 7 ps 0.3 title 'robot, measured', '' every ::1 using "
           "1:8 with lines title 'robot, predicted from its cycles'"
        << (twin ? ", 'twin.csv' every ::1 using 1:7 with lines title 'twin'" : "") << "\nunset multiplot\n";
      if (std::string output; !plot_with_gnuplot(o->out, "replay.gp", g.str(), "replay.png", output))
        std::fprintf(stderr, "korevo replay: no plot (%s/replay.png): %s\n", o->out.c_str(), output.c_str());
    }
    std::printf("wrote %s: robot.csv%s, replay.gp, replay.png\n", o->out.c_str(), twin ? ", twin.csv" : "");
  });
}

}  // namespace korevo::cli
