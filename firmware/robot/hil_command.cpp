// korevo-robot hil: serves hardware-in-the-loop sessions for `korevo hil`
// (docs/calibration.md, "Hardware in the loop").
#include <sys/utsname.h>
#include <time.h>

#include <cstdio>
#include <memory>
#include <string>

#include "command_args.hpp"
#include "commands.hpp"
#include "hil_server.hpp"
#include "korevo/hil/connection.hpp"
#include "robot_run.hpp"

namespace korevo::robot {
namespace {

std::uint32_t clock_resolution_ns() {
  timespec res{};
  clock_getres(CLOCK_MONOTONIC, &res);
  return static_cast<std::uint32_t>(res.tv_sec * 1'000'000'000 + res.tv_nsec);
}

}  // namespace

const char* const kHilUsage =
    "usage: korevo-robot hil --listen ADDRESS:PORT [--key FILE] [--config FILE] [--profile FILE]\n"
    "                        [--sessions N] [--idle-timeout S] [--session-limit S] [--frame-budget-ms MS]\n"
    "Serves hardware-in-the-loop sessions for `korevo hil --robot ADDRESS:PORT`: evaluates the\n"
    "desktop's program on every frame it sends and answers with the outputs and the measured\n"
    "times. The motors are never used. One session at a time; a second client is told at once\n"
    "that the robot is busy. Ends on SIGINT/SIGTERM (within one image operation), or after N\n"
    "sessions.\n"
    "  --listen ADDRESS:PORT  one unicast IPv4 address of this robot (not 0.0.0.0, a broadcast or\n"
    "                         multicast address); port 0: any free port, printed\n"
    "  --key FILE             a shared key (64 hex digits, mode 0600): every message is then\n"
    "                         authenticated, and clients without the key are refused\n"
    "  --idle-timeout S       longest wait for the next frame (default 30)\n"
    "  --session-limit S      longest session (default 3600)\n"
    "  --frame-budget-ms MS   a frame's evaluations (all repeats) running longer are abandoned and\n"
    "                         answered as over budget (default 60000)\n"
    "Without --key anyone who can reach the port can make the robot compute (never move):\n"
    "docs/calibration.md, \"Trust\".\n";

int hil_command(int argc, char** argv) {
  Args a;
  int exit_code = 0;
  if (!parse_command("hil", argc, argv, a,
                     "--listen --key --config --profile --sessions --idle-timeout --session-limit --frame-budget-ms",
                     kHilUsage, "--listen", exit_code))
    return exit_code;
  hil::Endpoint at;
  Error err;
  if (!hil::parse_endpoint(a.listen, at, err) || !hil::is_listenable(at.address, err)) {
    std::fprintf(stderr, "korevo-robot hil: --listen: %s\n", err.to_string().c_str());
    return 2;
  }
  hil::SharedKey key;
  if (!a.key.empty() && !hil::load_shared_key(a.key, key, err)) {
    std::fprintf(stderr, "korevo-robot hil: --key %s\n", err.to_string().c_str());
    return 2;
  }
  config::RobotSetup setup;
  if (!load("hil", a, setup)) return 2;
  install_stop_handlers();
  hil::Listener listener;
  if (!listener.open(at, err)) {
    std::fprintf(stderr, "korevo-robot hil: %s\n", err.to_string().c_str());
    return 3;
  }
  at.port = listener.port();
  std::printf(
      "korevo-robot hil: listening on %s (motors not used; %s)\n", hil::to_string(at).c_str(),
      a.key.empty() ? "no key: anyone who reaches this port may use it" : "messages authenticated with the key");
  std::fflush(stdout);
  auto interp = std::make_unique<Interpreter>(setup.profile);
  HilServerOptions o;
  o.idle_timeout_ms = a.idle_timeout_s * 1000;
  o.session_limit_ms = a.session_limit_s * 1000;
  o.frame_budget_ms = a.frame_budget_ms;
  o.key = a.key.empty() ? nullptr : &key;
  o.clock_resolution_ns = clock_resolution_ns();
  utsname u{};
  uname(&u);
  o.robot_text = std::string("korevo-robot ") + KOREVO_VERSION + " on " + u.sysname + " " + u.release + " " + u.machine;
  run_hil_server(listener, *interp, o, a.sessions, stderr);
  return 0;
}

}  // namespace korevo::robot
