#pragma once
// korevo-robot hil: the robot's side of a hardware-in-the-loop session
// (protocol in korevo/hil/protocol.hpp). It evaluates the desktop's program
// on every frame the desktop sends, times the read-out and the evaluation
// with CLOCK_MONOTONIC, and answers. The motors are never opened.
//
// What a peer on the network can do (docs/calibration.md, "Trust"): make
// the robot compute, one session at a time, within the limits below; never
// move it. With a shared key only its holders can do even that.
#include <cstdint>
#include <cstdio>
#include <string>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/hil/connection.hpp"

namespace korevo::robot {

struct HilServerOptions {
  int hello_timeout_ms = 10'000;  // from connecting to the Hello
  // With a key: a connection must prove it within this time (its Hello's
  // tag) before it may take the session; until then it is one of at most
  // kMaxUnprovenPeers, the oldest dropped to make room for the newest.
  int proof_timeout_ms = 1'000;
  int idle_timeout_ms = 30'000;         // between frames (--idle-timeout)
  int session_limit_ms = 3'600'000;     // a session's whole length (--session-limit)
  int frame_budget_ms = 60'000;         // a frame's evaluations, all repeats (--frame-budget-ms)
  const hil::SharedKey* key = nullptr;  // --key: every message tagged and checked
  std::string robot_text;               // what Ready says the robot is
  std::uint32_t clock_resolution_ns = 0;
};

struct HilSessionReport {
  bool completed = false;  // ended by the desktop's Bye
  std::uint64_t frames = 0;
  std::uint64_t over_budget = 0;  // frames answered as over the budget
  std::string ended_by;           // "Bye", or what went wrong
};

inline constexpr int kMaxUnprovenPeers = 16;

// One session on an accepted connection (keyed already when options.key is
// set); returns when it ends, having told the desktop why (an Error message)
// unless the connection was lost. `hello`: the session's Hello when it was
// received already (the keyed server's doorman reads it), else the session
// waits for it. The stop handlers must be installed: a stop signal ends the
// session within one matrix operation, even mid-frame.
HilSessionReport serve_hil_session(hil::Connection& c, Interpreter& interpreter, const HilServerOptions& options,
                                   const hil::Hello* hello = nullptr);

// Serves sessions on `listener`, one at a time, until a stop signal or
// `max_sessions` sessions (0: no limit). A client that connects while a
// session runs is refused at once with an Error saying the robot is busy.
// With a key, a connection takes the session only once its Hello verifies:
// strangers that connect and send nothing, or half a Hello, never keep the
// key's holder waiting (at most proof_timeout_ms each, several at once).
// Each session's report goes to `log` as one line.
void run_hil_server(hil::Listener& listener, Interpreter& interpreter, const HilServerOptions& options,
                    int max_sessions, std::FILE* log);

}  // namespace korevo::robot
