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
  Error err;
  const hil::Received got = c.receive(m, timeout_ms, err);
  if (got != hil::Received::Ok) {
    r.error = std::string("waiting for ") + hil::type_name(type) + ": " + err.to_string();
    return false;
  }
  if (m.type == hil::Type::Error) {
    // On a keyed session an untagged Error is shown as such: anyone on the
    // way could have sent it (it can only end the run).
    r.error =
        std::string(c.auth() && !m.authenticated ? "the robot (unauthenticated) refused: " : "the robot refused: ") +
        m.error;
    return false;
  }
  if (m.type != type) {
    r.error = std::string("expected ") + hil::type_name(type) + ", the robot sent " + hil::type_name(m.type);
    return false;
  }
  return true;
}

// The controller's evaluation seam in a HIL run: each frame goes to the
// robot, which evaluates it and answers with its outputs and the time it
// measured; the step is charged that time. The desktop's interpreter
// evaluates the frame too, for the bit-for-bit check and the predicted time.
// A failure of the link or the robot is kept in the report and fails the
// step (the motors stop); run_hil then ends the run.
class RobotEvaluator final : public controller::FrameEvaluator {
 public:
  RobotEvaluator(hil::Connection& c, Interpreter& interp, hal::Clock& clock, const HilOptions& o, HilReport& r)
      : c_(c), interp_(interp), clock_(clock), o_(o), r_(r) {}

  controller::FrameOutputs evaluate(const Program& program, const hal::Frame& f) override {
    controller::FrameOutputs out;
    HilStep s;
    s.sequence = f.sequence;
    s.start_us = clock_.now_us();
    out.frame_ok = interp_.set_image(f.data, f.width, f.height, f.bytes_per_line);
    if (!out.frame_ok) return out;
    const EvalResult e = interp_.run(program, &s.counts.ops);
    s.counts.readout_calls = 1;
    s.counts.readout_pixels = std::int64_t{f.width} * f.height;
    s.predicted_cycles = interp_.image_cycles() + e.cycles;
    const CostProfile& cost = interp_.profile();
    s.predicted_us = static_cast<double>(s.predicted_cycles) * 1e6 / cost.cpu_hz;
    out.state = interp_.state();  // the robot's too, when the answers are identical
    s.desktop_omega_q16 = e.omega;
    s.desktop_v_q16 = e.v;

    buffer_.clear();
    hil::encode_frame(f.sequence, f.width, f.height, f.data, f.bytes_per_line, buffer_);
    Error err;
    const double t0 = wall_us();
    if (!c_.send(buffer_, err)) {
      r_.error = "sending frame " + std::to_string(f.sequence) + ": " + err.to_string();
      return out;
    }
    hil::Message m;
    if (!expect(c_, hil::Type::Answer, o_.answer_timeout_ms, m, r_)) return out;
    s.round_trip_us = wall_us() - t0;
    const hil::Answer& a = m.answer;
    if (a.sequence != f.sequence) {
      r_.error = "the answer to frame " + std::to_string(f.sequence) + " is for frame " + std::to_string(a.sequence);
      return out;
    }
    if (a.status == hil::AnswerStatus::OverBudget) {
      r_.error = "frame " + std::to_string(f.sequence) + " took the robot more than its frame budget of " +
                 std::to_string(r_.robot.frame_budget_ms) +
                 " ms (korevo-robot hil --frame-budget-ms); it was abandoned";
      return out;
    }
    out.ok = a.status == hil::AnswerStatus::Ok;
    out.omega = a.omega_q16;
    out.v = a.v_q16;
    // Robot time: what the robot measured (the loop and the motors as profiled, by the controller).
    out.readout_cycles = static_cast<std::int64_t>(static_cast<double>(a.readout_ns) * cost.cpu_hz / 1e9);
    out.program_cycles = static_cast<std::int64_t>(static_cast<double>(a.program_ns) * cost.cpu_hz / 1e9);
    s.omega_q16 = a.omega_q16;
    s.v_q16 = a.v_q16;
    s.readout_ns = a.readout_ns;
    s.program_ns = a.program_ns;
    s.measured_us = static_cast<double>(a.readout_ns + a.program_ns) / 1000.0;
    s.identical = out.ok == e.ok && a.omega_q16 == e.omega && a.v_q16 == e.v;
    s.cycles_equal = a.cycles == e.cycles;
    r_.steps.push_back(s);
    return out;
  }

  const CostProfile& profile() const override { return interp_.profile(); }

 private:
  hil::Connection& c_;
  Interpreter& interp_;
  hal::Clock& clock_;
  const HilOptions& o_;
  HilReport& r_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace

HilReport run_hil(hil::Connection& c, Simulation& sim, const Program& program, Interpreter& interp,
                  const HilOptions& o) {
  HilReport r;
  std::vector<std::uint8_t> out;
  Error err;
  const RobotModel& robot = sim.robot();
  hil::Hello hello{static_cast<std::uint16_t>(robot.camera.width),
                   static_cast<std::uint16_t>(robot.camera.height),
                   static_cast<std::uint16_t>(o.repeats),
                   format_expression(program),
                   {}};
  if (c.auth()) hello.nonce = c.auth()->own_nonce();
  hil::encode_hello(hello, out);
  hil::Message m;
  if (!c.send(out, err)) {
    r.error = "sending Hello: " + err.to_string();
    return r;
  }
  if (!expect(c, hil::Type::Ready, o.answer_timeout_ms, m, r)) return r;
  r.robot = m.ready;
  if (c.auth()) c.auth()->set_peer_nonce(m.ready.nonce);

  // The robot's own loop, with the robot as its evaluator. The state
  // primitives' registers start at zero here and, for the session, on the robot.
  interp.reset_state();
  hal::SimulatedBoard board(sim, camera_timing(robot));
  RobotEvaluator remote(c, interp, board, o, r);
  controller::ControllerConfig cc;
  cc.limits = robot.limits;
  controller::Controller loop(board.board(), remote, cc);
  while (!sim.finished()) {
    loop.step(program);
    if (!r.error.empty()) return r;
  }
  out.clear();
  hil::encode_bye(out);
  if (!c.send(out, err)) {
    r.error = "sending Bye: " + err.to_string();
    return r;
  }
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
    calibration::TimingSample p{
        calibration::SampleKind::Program,     width, height, 1, static_cast<std::int64_t>(s.program_ns), s.counts,
        "frame " + std::to_string(s.sequence)};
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
