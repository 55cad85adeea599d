#include "korevo/desktop/hil_run.hpp"

#include <chrono>
#include <cmath>

#include "korevo/controller/controller.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/run.hpp"

namespace korevo::desktop {
namespace {

double wall_us() {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The robot's answer to what was just sent: anything else ends the run.
bool expect(hil::Connection& c, hil::Type type, int timeout_ms, hil::Message& m, HilReport& r) {
  std::string err;
  const hil::Received got = c.receive(m, timeout_ms, err);
  if (got != hil::Received::Ok) {
    r.error = std::string("waiting for ") + hil::type_name(type) + ": " + err;
    return false;
  }
  if (m.type == hil::Type::Error) {
    // On a keyed session an untagged Error is shown as such: anyone on the
    // way could have sent it (it can only end the run).
    r.error = std::string(c.auth() && !m.authenticated ? "the robot (unauthenticated) refused: " : "the robot refused: ") +
              m.error;
    return false;
  }
  if (m.type != type) {
    r.error = std::string("expected ") + hil::type_name(type) + ", the robot sent " + hil::type_name(m.type);
    return false;
  }
  return true;
}

}  // namespace

HilReport run_hil(hil::Connection& c, Simulation& sim, const Program& program, Interpreter& interp,
                  const RobotModel& robot, const DriveLimits& limits, const HilOptions& o) {
  HilReport r;
  std::vector<std::uint8_t> out;
  std::string err;
  hil::Hello hello{static_cast<std::uint16_t>(robot.camera.width), static_cast<std::uint16_t>(robot.camera.height),
                   static_cast<std::uint16_t>(o.repeats), format_expression(program), {}};
  if (c.auth()) hello.nonce = c.auth()->own_nonce();
  hil::encode_hello(hello, out);
  hil::Message m;
  if (!c.send(out, err)) return r.error = "sending Hello: " + err, r;
  if (!expect(c, hil::Type::Ready, o.answer_timeout_ms, m, r)) return r;
  r.robot = m.ready;
  if (c.auth()) c.auth()->set_peer_nonce(m.ready.nonce);

  hal::SimulatedBoard board(sim, camera_timing(robot));
  const CostProfile& cost = interp.profile();
  const std::int64_t frame_timeout_us = controller::ControllerConfig{}.frame_timeout_us;  // the robot loop's
  while (!sim.finished()) {
    hal::Frame f;
    const hal::CameraStatus cs = board.next_frame(board.now_us() + frame_timeout_us, f);
    if (cs != hal::CameraStatus::Ok) {
      board.stop();
      continue;
    }
    HilStep s;
    s.sequence = f.sequence;
    s.start_us = board.now_us();
    interp.set_image(f.data, f.width, f.height, f.bytes_per_line);
    const EvalResult e = interp.run(program, &s.counts.ops);
    s.counts.readout_calls = 1;
    s.counts.readout_pixels = std::int64_t{f.width} * f.height;
    s.predicted_cycles = interp.image_cycles() + e.cycles;
    s.predicted_us = static_cast<double>(s.predicted_cycles) * 1e6 / cost.cpu_hz;
    s.desktop_omega_q16 = e.omega;
    s.desktop_v_q16 = e.v;

    out.clear();
    hil::encode_frame(f.sequence, f.width, f.height, f.data, f.bytes_per_line, out);
    const double t0 = wall_us();
    if (!c.send(out, err)) return r.error = "sending frame " + std::to_string(f.sequence) + ": " + err, r;
    if (!expect(c, hil::Type::Answer, o.answer_timeout_ms, m, r)) return r;
    s.round_trip_us = wall_us() - t0;
    const hil::Answer& a = m.answer;
    if (a.sequence != f.sequence) {
      r.error = "the answer to frame " + std::to_string(f.sequence) + " is for frame " + std::to_string(a.sequence);
      return r;
    }
    if (a.status == hil::AnswerStatus::OverBudget) {
      r.error = "frame " + std::to_string(f.sequence) + " took the robot more than its frame budget of " +
                std::to_string(r.robot.frame_budget_ms) + " ms (korevo-robot hil --frame-budget-ms); it was abandoned";
      return r;
    }
    const bool ok = a.status == hil::AnswerStatus::Ok;
    s.omega_q16 = a.omega_q16;
    s.v_q16 = a.v_q16;
    s.readout_ns = a.readout_ns;
    s.program_ns = a.program_ns;
    s.measured_us = static_cast<double>(a.readout_ns + a.program_ns) / 1000.0;
    s.identical = ok == e.ok && a.omega_q16 == e.omega && a.v_q16 == e.v;
    s.cycles_equal = a.cycles == e.cycles;
    r.steps.push_back(s);

    // Robot time: what the robot measured, then the loop and the motors as profiled.
    const std::int64_t measured_cycles =
        static_cast<std::int64_t>(static_cast<double>(a.readout_ns + a.program_ns) * cost.cpu_hz / 1e9);
    board.elapse(measured_cycles + cost.loop_overhead_cycles, cost.cpu_hz);
    const DriveCommand cmd = ok ? drive_command(a.omega_q16, a.v_q16, limits) : DriveCommand{};
    board.set_wheel_speeds(cmd.left, cmd.right);
    board.elapse(std::int64_t{cost.motor_command_us} * cost.cpu_hz / 1'000'000, cost.cpu_hz);
  }
  out.clear();
  hil::encode_bye(out);
  if (!c.send(out, err)) return r.error = "sending Bye: " + err, r;
  if (!expect(c, hil::Type::Bye, o.answer_timeout_ms, m, r)) return r;
  r.completed = true;
  r.result = sim.result();
  return r;
}

calibration::TimingSamples hil_timing_samples(const HilReport& report, int width, int height) {
  calibration::TimingSamples t;
  t.cpu_hz = report.robot.cpu_hz;
  t.clock_resolution_ns = report.robot.clock_resolution_ns;
  t.meta.emplace_back("robot", report.robot.robot);
  t.meta.emplace_back("source", "korevo hil");
  for (const HilStep& s : report.steps) {
    calibration::TimingSample p{calibration::SampleKind::Program, width, height, 1,
                                static_cast<std::int64_t>(s.program_ns), s.counts, "frame " + std::to_string(s.sequence)};
    p.counts.readout_calls = p.counts.readout_pixels = 0;
    t.samples.push_back(p);
    calibration::SampleCounts rc;
    rc.readout_calls = 1;
    rc.readout_pixels = s.counts.readout_pixels;
    t.samples.push_back({calibration::SampleKind::Readout, width, height, 1, static_cast<std::int64_t>(s.readout_ns),
                         rc, "frame " + std::to_string(s.sequence)});
  }
  return t;
}

}  // namespace korevo::desktop
