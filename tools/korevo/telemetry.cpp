// korevo telemetry: reads a robot run's telemetry file (korevo-robot run
// --telemetry; layout in docs/robot.md) and prints a summary, or writes it
// as CSV for plotting and for setting beside a simulated run.
#include <cstdio>
#include <memory>
#include <sstream>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/controller/telemetry.hpp"

namespace korevo::cli {

void add_telemetry_command(CLI::App& app) {
  struct Options {
    std::string file, csv;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("telemetry",
                                     "Summarise a robot run's telemetry file (korevo-robot run "
                                     "--telemetry), or write it as CSV");
  cmd->add_option("file", o->file, "telemetry file")->required();
  cmd->add_option("--csv", o->csv, "write every record to this CSV file");
  cmd->callback([o] {
    controller::TelemetryHeader h;
    std::vector<controller::TelemetryRecord> recs;
    read_telemetry_or_throw(o->file, h, recs);
    std::printf("%s: %zu records (of %llu written, ring of %u)\n", o->file.c_str(), recs.size(),
                static_cast<unsigned long long>(h.written), h.capacity);
    if (recs.empty()) return;
    double step_us = 0, cycles = 0;
    std::uint32_t dropped = 0, faults = 0;
    for (std::size_t i = 0; i < recs.size(); ++i) {
      step_us += static_cast<double>(recs[i].end_us - recs[i].start_us);
      cycles += static_cast<double>(recs[i].program_cycles);
      if (i > 0 && recs[i].sequence > recs[i - 1].sequence + 1) dropped += recs[i].sequence - recs[i - 1].sequence - 1;
      faults += recs[i].status != 0;
    }
    const double n = static_cast<double>(recs.size());
    std::printf(
        "span %.2f s; mean step %.0f us measured, %.0f us predicted by the profile (%.0f cycles at %d Hz); "
        "%u frames skipped; %u steps with a fault\n",
        static_cast<double>(recs.back().end_us - recs.front().start_us) * 1e-6, step_us / n,
        cycles / n / h.cpu_hz * 1e6, cycles / n, h.cpu_hz, dropped, faults);
    if (o->csv.empty()) return;
    std::string c =
        "sequence,status,capture_us,start_us,end_us,program_cycles,omega,v,left_mps,right_mps,odometry_left,"
        "odometry_right,state0,state1,state2,state3,last_omega,last_v\n";
    for (const controller::TelemetryRecord& r : recs) {
      char line[384];
      std::snprintf(
          line, sizeof line, "%u,%s,%lld,%lld,%lld,%lld,%.5f,%.5f,%.5f,%.5f,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
          r.sequence, controller::step_status_name(static_cast<controller::StepStatus>(r.status)),
          static_cast<long long>(r.capture_us), static_cast<long long>(r.start_us), static_cast<long long>(r.end_us),
          static_cast<long long>(r.program_cycles), r.omega_q16 / 65536.0, r.v_q16 / 65536.0, r.left_q16 / 65536.0,
          r.right_q16 / 65536.0, r.odometry_left, r.odometry_right, r.state_q16[0] / 65536.0, r.state_q16[1] / 65536.0,
          r.state_q16[2] / 65536.0, r.state_q16[3] / 65536.0, r.last_omega_q16 / 65536.0, r.last_v_q16 / 65536.0);
      c += line;
    }
    write_file_or_throw(o->csv, c);
    std::printf("wrote %s\n", o->csv.c_str());
  });
}

}  // namespace korevo::cli
