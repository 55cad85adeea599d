// korevo hil: a hardware-in-the-loop run. The simulated world on this
// machine, the program on the robot (korevo-robot hil --listen), closed
// through the robot's answers; reports predicted against measured time,
// bit-identity with this machine's interpreter, and the round trips.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/calibration_fit.hpp"
#include "korevo/desktop/hil_run.hpp"
#include "korevo/desktop/run.hpp"
#include "measured_profile.hpp"

namespace korevo::cli {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

void add_hil_command(CLI::App& app) {
  struct Options {
    std::string robot, program, config = config::kDefaultRobotPath, profile, out = "hil-out", fit, key;
    WorldOptions world;
    std::uint64_t seed = 1;
    double seconds = 20;
    int repeats = 1, timeout_ms = 10'000;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "hil",
      "Hardware in the loop: run PROGRAM on the robot (korevo-robot hil --listen) in the simulated world, "
      "lock-step; report predicted against measured time and whether every output equals this machine's");
  cmd->add_option("--robot", o->robot, "the robot's ADDRESS:PORT (numeric IPv4)")->required();
  cmd->add_option("program", o->program, "program file (.kvp)")->required();
  cmd->add_option("--seconds", o->seconds, "robot time of the run")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the line and the start (run 1 of korevo simulate's)")
      ->capture_default_str();
  o->world.declare(cmd, "black", true);
  cmd->add_option("--repeats", o->repeats, "evaluations the robot times per frame (a coarse robot clock)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--timeout-ms", o->timeout_ms, "longest wait for each answer")
      ->check(CLI::Range(100, 600000))
      ->capture_default_str();
  cmd->add_option("--config", o->config, "robot description")->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile of the prediction (default: the robot description's)");
  cmd->add_option("--out", o->out, "folder for hil.csv (one line a frame)")->capture_default_str();
  cmd->add_option("--key", o->key,
                  "shared key file of the robot's --key (64 hex digits, mode 0600): every message authenticated");
  cmd->add_option("--fit-profile", o->fit, "refit the cost profile from the run's measurements and write it here");
  cmd->callback([o] {
    const config::RobotSetup setup = load_setup_or_throw(o->config, o->profile);
    desktop::SimulationConfig sc;
    sc.seconds = o->seconds;
    const desktop::Twin twin = o->world.twin(setup.robot, sc);
    Program program;
    load_program_or_throw(o->program, program);
    warn_world_provenance(o->program, twin.world());
    hil::Endpoint at;
    Error err;
    if (!hil::parse_endpoint(o->robot, at, err)) throw CommandError("--robot: " + err.to_string());
    hil::SharedKey key;
    if (!o->key.empty() && !hil::load_shared_key(o->key, key, err)) throw CommandError("--key " + err.to_string());
    make_folder_or_throw(o->out);

    const desktop::RobotModel& robot = twin.robot();
    const desktop::Scenario sn = twin.scenario(o->seed, 0);
    std::unique_ptr<desktop::ViewCamera> camera = twin.camera(sn.world);
    desktop::Simulation sim = twin.new_simulation(sn, *camera);
    auto interp = std::make_unique<Interpreter>(setup.profile);

    hil::Connection link = hil::Connection::connect(at, 5000, err);
    if (!link.is_open()) throw CommandError(err.to_string());
    if (!o->key.empty()) link.use_key(key, hil::Role::Desktop);
    desktop::HilOptions ho;
    ho.repeats = o->repeats;
    ho.answer_timeout_ms = o->timeout_ms;
    const desktop::HilReport r = desktop::run_hil(link, sim, program, *interp, ho);
    if (!r.robot.robot.empty())
      std::printf("robot: %s, clock resolution %u ns, profile at %d Hz\n", r.robot.robot.c_str(),
                  r.robot.clock_resolution_ns, r.robot.cpu_hz);

    // A session refused or lost before its first frame measured nothing: an
    // earlier session's table stays as it was.
    if (r.steps.empty())
      throw CommandError("hil: no frame ran (" + (r.error.empty() ? std::string("the robot answered none") : r.error) +
                         "); " + o->out + "/hil.csv is left as it was");
    std::string csv =
        "sequence,start_us,predicted_us,measured_us,readout_ns,program_ns,error_pct,identical,cycles_equal,"
        "omega,v,desktop_omega,desktop_v,round_trip_us\n";
    std::vector<double> ape, rtt;
    std::size_t identical = 0, cycles_equal = 0;
    double worst = 0;
    std::uint32_t worst_seq = 0;
    for (const desktop::HilStep& s : r.steps) {
      const double e = s.measured_us > 0 ? 100 * (s.predicted_us - s.measured_us) / s.measured_us : 0;
      ape.push_back(std::abs(e));
      rtt.push_back(s.round_trip_us);
      if (std::abs(e) > worst) worst = std::abs(e), worst_seq = s.sequence;
      identical += s.identical;
      cycles_equal += s.cycles_equal;
      char line[400];
      std::snprintf(line, sizeof line, "%u,%lld,%.1f,%.1f,%llu,%llu,%.2f,%d,%d,%.6f,%.6f,%.6f,%.6f,%.0f\n", s.sequence,
                    static_cast<long long>(s.start_us), s.predicted_us, s.measured_us,
                    static_cast<unsigned long long>(s.readout_ns), static_cast<unsigned long long>(s.program_ns), e,
                    s.identical ? 1 : 0, s.cycles_equal ? 1 : 0, s.omega_q16 / 65536.0, s.v_q16 / 65536.0,
                    s.desktop_omega_q16 / 65536.0, s.desktop_v_q16 / 65536.0, s.round_trip_us);
      csv += line;
    }
    write_file_or_throw(o->out + "/hil.csv", csv);
    const std::size_t n = r.steps.size();
    double mape = 0;
    for (double x : ape) mape += x;
    mape = n ? mape / static_cast<double>(n) : 0;
    std::printf("frames %zu, robot time %.2f s%s\n", n, static_cast<double>(sim.time_ns()) * 1e-9,
                r.completed ? "" : " (not completed)");
    std::printf("time: predicted against measured, mean absolute error %.1f%%, worst %.1f%% (frame %u)\n", mape, worst,
                worst_seq);
    std::printf("outputs: %zu of %zu bit-identical to this machine's interpreter%s; cycle counts equal in %zu\n",
                identical, n, identical == n ? "" : " (MISMATCH)", cycles_equal);
    std::printf("round trip: median %.0f us, 95%% %.0f us, worst %.0f us\n", percentile(rtt, 0.5),
                percentile(rtt, 0.95), percentile(rtt, 1.0));
    if (r.completed)
      std::printf("fitness %.3f (%d segments visited), path %.2f m\n", r.result.fitness, r.result.visited,
                  r.result.distance_m);
    std::printf("wrote %s/hil.csv\n", o->out.c_str());
    if (!o->fit.empty()) {
      CostProfile prior;
      const desktop::ProfileFit fit = fit_profile_or_throw(
          desktop::hil_timing_samples(r, robot.camera.width, robot.camera.height), setup.profile_path, prior);
      write_checked_or_throw(o->fit,
                             measured_profile_text(fit, "korevo hil (" + o->program + ")", r.robot.robot,
                                                   long{robot.camera.width} * robot.camera.height),
                             loads_as_profile);
      std::printf("wrote %s: %s; only the entries this program uses are refitted\n", o->fit.c_str(),
                  fit_summary(fit).c_str());
    }
    if (!r.completed) throw CommandError("hil: " + r.error);
    if (identical != n) throw CommandError("hil: outputs differ between the robot and this machine");
  });
}

}  // namespace korevo::cli
