#pragma once
// korevo-robot hil: the robot's side of a hardware-in-the-loop session
// (protocol in korevo/hil/protocol.hpp). It evaluates the desktop's program
// on every frame the desktop sends, times the read-out and the evaluation
// with CLOCK_MONOTONIC, and answers. The motors are never opened.
#include <cstdint>
#include <cstdio>
#include <string>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/hil/connection.hpp"

namespace korevo::robot {

struct HilServerOptions {
  int hello_timeout_ms = 10'000;   // from connecting to the Hello
  int idle_timeout_ms = 30'000;    // between frames
  std::string robot_text;          // what Ready says the robot is
  std::uint32_t clock_resolution_ns = 0;
};

struct HilSessionReport {
  bool completed = false;  // ended by the desktop's Bye
  std::uint64_t frames = 0;
  std::string ended_by;    // "Bye", or what went wrong
};

// One session on an accepted connection; returns when it ends, having told
// the desktop why (an Error message) unless the connection was lost.
HilSessionReport serve_hil_session(hil::Connection& c, Interpreter& interpreter, const HilServerOptions& options);

}  // namespace korevo::robot
