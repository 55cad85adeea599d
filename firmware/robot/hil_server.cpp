#include "hil_server.hpp"

#include <time.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "korevo/core/program_text.hpp"
#include "robot_run.hpp"

namespace korevo::robot {
namespace {

std::uint64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000u + static_cast<std::uint64_t>(t.tv_nsec);
}

HilSessionReport refuse(hil::Connection& c, HilSessionReport r, const std::string& why) {
  std::vector<std::uint8_t> out;
  hil::encode_error(why, out);
  std::string ignored;
  c.send(out, ignored);
  c.close();
  r.ended_by = why;
  return r;
}

}  // namespace

HilSessionReport serve_hil_session(hil::Connection& c, Interpreter& interp, const HilServerOptions& o) {
  HilSessionReport r;
  hil::Message m;
  std::string err;
  // Waits in slices of 500 ms, so that a stop signal ends the wait.
  auto receive = [&](int timeout_ms) {
    for (int waited = 0;; waited += 500) {
      const hil::Received got = c.receive(m, std::min(500, timeout_ms - waited), err);
      if (got != hil::Received::Timeout || stop_requested() || waited + 500 >= timeout_ms) return got;
    }
  };
  hil::Received got = receive(o.hello_timeout_ms);
  if (stop_requested()) return refuse(c, r, "the robot was stopped (signal)");
  if (got == hil::Received::Closed) return r.ended_by = "connection lost before Hello: " + err, r;
  if (got != hil::Received::Ok) return refuse(c, r, "expected Hello: " + err);
  if (m.type != hil::Type::Hello) return refuse(c, r, std::string("expected Hello, got ") + hil::type_name(m.type));
  const hil::Hello hello = m.hello;
  auto program = std::make_unique<Program>();
  LoadError le;
  if (!parse_expression(hello.program, *program, le)) return refuse(c, r, "program: " + le.to_string("Hello"));

  std::vector<std::uint8_t> out;
  hil::encode_ready({interp.profile().cpu_hz, o.clock_resolution_ns, o.robot_text}, out);
  if (!c.send(out, err)) return r.ended_by = "connection lost: " + err, r;

  bool first = true;
  std::uint32_t last = 0;
  while (!stop_requested()) {
    got = receive(o.idle_timeout_ms);
    if (stop_requested()) break;
    if (got == hil::Received::Timeout) return refuse(c, r, "no frame for " + std::to_string(o.idle_timeout_ms / 1000) + " s");
    if (got == hil::Received::Closed)
      return r.ended_by = "connection lost after " + std::to_string(r.frames) + " frames: " + err, r;
    if (got == hil::Received::Malformed) return refuse(c, r, "malformed message: " + err);
    if (m.type == hil::Type::Bye) {
      out.clear();
      hil::encode_bye(out);
      c.send(out, err);
      c.close();
      r.completed = true;
      r.ended_by = "Bye";
      return r;
    }
    if (m.type != hil::Type::Frame)
      return refuse(c, r, std::string("expected Frame or Bye, got ") + hil::type_name(m.type));
    const hil::Frame& f = m.frame;
    if (f.width != hello.width || f.height != hello.height)
      return refuse(c, r, "Frame " + std::to_string(f.sequence) + " is " + std::to_string(f.width) + "x" +
                              std::to_string(f.height) + ", the Hello said " + std::to_string(hello.width) + "x" +
                              std::to_string(hello.height));
    if (!first && f.sequence <= last)
      return refuse(c, r, "Frame " + std::to_string(f.sequence) + " out of order (after " + std::to_string(last) + ")");
    first = false;
    last = f.sequence;
    hil::Answer a;
    a.sequence = f.sequence;
    EvalResult e;
    std::uint64_t readout = 0, evaluation = 0;
    for (int k = 0; k < hello.repeats; ++k) {
      const std::uint64_t t0 = now_ns();
      interp.set_image(f.gray, f.width, f.height, f.width);
      const std::uint64_t t1 = now_ns();
      e = interp.run(*program);
      const std::uint64_t t2 = now_ns();
      readout += t1 - t0;
      evaluation += t2 - t1;
    }
    a.ok = e.ok ? 1 : 0;
    a.omega_q16 = e.omega;
    a.v_q16 = e.v;
    a.cycles = e.cycles;
    a.readout_ns = readout / hello.repeats;
    a.program_ns = evaluation / hello.repeats;
    out.clear();
    hil::encode_answer(a, out);
    if (!c.send(out, err)) return r.ended_by = "connection lost: " + err, r;
    ++r.frames;
  }
  return refuse(c, r, "the robot was stopped (signal)");
}

}  // namespace korevo::robot
