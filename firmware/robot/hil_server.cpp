#include "hil_server.hpp"

#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "korevo/core/program_text.hpp"
#include "monotonic_clock.hpp"
#include "stop_signals.hpp"

namespace korevo::robot {
namespace {

void send_error(hil::Connection& c, const std::string& why) {
  std::vector<std::uint8_t> out;
  hil::encode_error(why, out);
  Error ignored;
  c.send(out, ignored);
  c.close();
}

HilSessionReport refuse(hil::Connection& c, HilSessionReport r, const std::string& why) {
  send_error(c, why);
  r.ended_by = why;
  return r;
}

std::string seconds_text(int ms) { return std::to_string(ms / 1000) + " s"; }

}  // namespace

HilSessionReport serve_hil_session(hil::Connection& c, Interpreter& interp, const HilServerOptions& o,
                                   const hil::Hello* received_hello) {
  interp.set_interrupt(interrupt_flag());  // a stop or the frame budget abandons an evaluation
  HilSessionReport r;
  hil::Message m;
  Error err;
  const std::int64_t session_end = monotonic_ns() + std::int64_t{o.session_limit_ms} * 1'000'000;
  // Waits in slices of 500 ms, so that a stop signal ends the wait.
  auto receive = [&](int timeout_ms) {
    for (int waited = 0;; waited += 500) {
      const hil::Received got = c.receive(m, std::min(500, timeout_ms - waited), err);
      if (got != hil::Received::Timeout || stop_requested() || waited + 500 >= timeout_ms) return got;
    }
  };
  hil::Received got = hil::Received::Ok;
  if (!received_hello) {
    got = receive(o.hello_timeout_ms);
    if (stop_requested()) return refuse(c, r, "the robot was stopped (signal)");
    if (got == hil::Received::Closed) {
      r.ended_by = "connection lost before Hello: " + err.to_string();
      return r;
    }
    if (got != hil::Received::Ok) return refuse(c, r, "expected Hello: " + err.to_string());
    if (m.type != hil::Type::Hello) return refuse(c, r, std::string("expected Hello, got ") + hil::type_name(m.type));
  }
  const hil::Hello hello = received_hello ? *received_hello : m.hello;
  if (c.auth()) c.auth()->set_peer_nonce(hello.nonce);
  auto program = std::make_unique<Program>();
  Error le;
  if (!parse_expression(hello.program, *program, le, "Hello")) return refuse(c, r, "program: " + le.to_string());
  interp.reset_state();  // the state primitives' registers live on the robot for the session

  std::vector<std::uint8_t> out;
  hil::Ready ready{
      interp.profile().cpu_hz, o.clock_resolution_ns, o.robot_text, static_cast<std::uint32_t>(o.frame_budget_ms), {}};
  if (c.auth()) ready.nonce = c.auth()->own_nonce();
  hil::encode_ready(ready, out);
  if (!c.send(out, err)) {
    r.ended_by = "connection lost: " + err.to_string();
    return r;
  }

  bool first = true;
  std::uint32_t last = 0;
  while (!stop_requested()) {
    const std::int64_t now = monotonic_ns();
    if (now >= session_end)
      return refuse(c, r,
                    "the session's time limit (" + seconds_text(o.session_limit_ms) + ") is reached; start another");
    const int left_ms =
        static_cast<int>(std::min<std::int64_t>((session_end - now) / 1'000'000 + 1, o.idle_timeout_ms));
    got = receive(left_ms);
    if (stop_requested()) break;
    if (got == hil::Received::Timeout && left_ms < o.idle_timeout_ms) continue;  // the session's end: above
    if (got == hil::Received::Timeout) return refuse(c, r, "no frame for " + seconds_text(o.idle_timeout_ms));
    if (got == hil::Received::Closed) {
      r.ended_by = "connection lost after " + std::to_string(r.frames) + " frames: " + err.to_string();
      return r;
    }
    if (got == hil::Received::Malformed) return refuse(c, r, "malformed message: " + err.to_string());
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
      return refuse(c, r,
                    "Frame " + std::to_string(f.sequence) + " is " + std::to_string(f.width) + "x" +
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
    int done = 0;
    start_frame_budget(o.frame_budget_ms);
    // Repeats time one frame: each starts from the state the frame found, so
    // that the session's state advances by one evaluation, as it would on the road.
    const ProgramState before = interp.state();
    for (; done < hello.repeats && !*interrupt_flag(); ++done) {
      interp.set_state(before);
      const std::int64_t t0 = monotonic_ns();
      interp.set_image(f.gray, f.width, f.height, f.width);
      const std::int64_t t1 = monotonic_ns();
      e = interp.run(*program);
      const std::int64_t t2 = monotonic_ns();
      readout += static_cast<std::uint64_t>(t1 - t0);
      evaluation += static_cast<std::uint64_t>(t2 - t1);
    }
    const bool over = end_frame_budget();
    if (stop_requested()) break;
    if (over) {
      // What was spent before it was abandoned, over the repeats begun.
      a.status = hil::AnswerStatus::OverBudget;
      const std::uint64_t begun = static_cast<std::uint64_t>(std::max(done, 1));
      a.readout_ns = readout / begun;
      a.program_ns = evaluation / begun;
      ++r.over_budget;
    } else {
      a.status = e.ok ? hil::AnswerStatus::Ok : hil::AnswerStatus::Failed;
      a.omega_q16 = e.omega;
      a.v_q16 = e.v;
      a.cycles = e.cycles;
      a.readout_ns = readout / hello.repeats;
      a.program_ns = evaluation / hello.repeats;
    }
    out.clear();
    hil::encode_answer(a, out);
    if (!c.send(out, err)) {
      r.ended_by = "connection lost: " + err.to_string();
      return r;
    }
    ++r.frames;
  }
  return refuse(c, r, "the robot was stopped (signal)");
}

namespace {

std::int64_t now_ms() { return monotonic_ns() / 1'000'000; }

// A connection on its way to the session loop, with its Hello when the
// doorman read it (keyed servers).
struct HandedConnection {
  hil::Connection connection;
  std::optional<hil::Hello> hello;
};

// A keyed connection that has not yet proved the key.
struct UnprovenPeer {
  hil::Connection connection;
  std::int64_t deadline_ms;
};

}  // namespace

void run_hil_server(hil::Listener& listener, Interpreter& interp, const HilServerOptions& o, int max_sessions,
                    std::FILE* log) {
  std::mutex mu;
  std::condition_variable handed;
  std::optional<HandedConnection> pending;
  bool busy = false, done = false;
  const auto taken = [&] {
    const std::lock_guard<std::mutex> lock(mu);
    return busy || pending.has_value();
  };
  const auto hand = [&](HandedConnection h) {
    const std::lock_guard<std::mutex> lock(mu);
    pending = std::move(h);
    handed.notify_one();
  };
  const auto refuse_busy = [&](hil::Connection& c) {
    send_error(c, "busy: the robot is serving another HIL session; try again when it ends");
    std::fprintf(log, "korevo-robot hil: refused a second client (busy)\n");
  };
  // The doorman: takes every connection at once, hands one to the session
  // loop when it is free, and refuses the others while a session runs, so a
  // second client learns at once instead of waiting in the backlog. With a
  // key, a connection is handed only once its Hello verifies: until then it
  // waits here, among at most kMaxUnprovenPeers, for proof_timeout_ms.
  std::thread doorman([&] {
    sigset_t alarm;
    sigemptyset(&alarm);
    sigaddset(&alarm, SIGALRM);
    pthread_sigmask(SIG_BLOCK, &alarm, nullptr);  // the frame budget's signal is the session's alone
    std::vector<UnprovenPeer> unproven;
    std::vector<pollfd> fds;
    for (;;) {
      {
        const std::lock_guard<std::mutex> lock(mu);
        if (done) break;
      }
      fds.assign(1, pollfd{listener.fd(), POLLIN, 0});
      std::int64_t wait_ms = 100;
      for (const UnprovenPeer& u : unproven) {
        fds.push_back(pollfd{u.connection.fd(), POLLIN, 0});
        wait_ms = std::min(wait_ms, std::max<std::int64_t>(0, u.deadline_ms - now_ms()));
      }
      ::poll(fds.data(), fds.size(), static_cast<int>(wait_ms));
      if (fds[0].revents & POLLIN) {
        Error err;
        hil::Connection c = listener.accept(0, err);
        if (!c.is_open()) {
          if (!err.message.empty()) std::fprintf(log, "korevo-robot hil: %s\n", err.to_string().c_str());
        } else if (taken()) {
          refuse_busy(c);
        } else if (!o.key) {
          hand({std::move(c), std::nullopt});
        } else {
          c.use_key(*o.key, hil::Role::Robot);
          if (unproven.size() >= static_cast<std::size_t>(kMaxUnprovenPeers)) {
            send_error(unproven.front().connection, "dropped: no Hello proving the key came, and others are waiting");
            unproven.erase(unproven.begin());
          }
          unproven.push_back({std::move(c), now_ms() + o.proof_timeout_ms});
        }
      }
      for (std::size_t i = 0; i < unproven.size();) {
        UnprovenPeer& u = unproven[i];
        hil::Message m;
        Error err;
        const hil::Received got = u.connection.receive_available(m, err);
        std::string why;
        if (got == hil::Received::Ok && m.type == hil::Type::Hello && m.authenticated) {
          if (taken())
            refuse_busy(u.connection);
          else
            hand({std::move(u.connection), m.hello});
        } else if (got == hil::Received::Ok) {
          why = std::string("expected Hello, got ") + hil::type_name(m.type);
        } else if (got == hil::Received::Malformed) {
          why = "expected Hello: " + err.to_string();
        } else if (got == hil::Received::Timeout && now_ms() < u.deadline_ms) {
          ++i;  // still within its time to prove the key
          continue;
        } else if (got == hil::Received::Timeout) {
          why = "no Hello proving the key within " + std::to_string(o.proof_timeout_ms) + " ms";
        }
        if (!why.empty()) {
          send_error(u.connection, why);
          std::fprintf(log, "korevo-robot hil: refused a client before its session: %s\n", why.c_str());
        }
        unproven.erase(unproven.begin() + static_cast<std::ptrdiff_t>(i));
      }
    }
    for (UnprovenPeer& u : unproven) send_error(u.connection, "the robot's HIL server is stopping");
  });
  int sessions = 0;
  while (!stop_requested() && (max_sessions == 0 || sessions < max_sessions)) {
    std::unique_lock<std::mutex> lock(mu);
    handed.wait_for(lock, std::chrono::milliseconds(500), [&] { return pending.has_value(); });
    if (!pending) continue;
    HandedConnection h = std::move(*pending);
    pending.reset();
    busy = true;
    lock.unlock();
    if (o.key && !h.hello) h.connection.use_key(*o.key, hil::Role::Robot);
    ++sessions;
    const HilSessionReport r = serve_hil_session(h.connection, interp, o, h.hello ? &*h.hello : nullptr);
    std::fprintf(log, "korevo-robot hil: session %d: %llu frames (%llu over budget), ended by %s\n", sessions,
                 static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.over_budget),
                 r.ended_by.c_str());
    std::fflush(log);
    lock.lock();
    busy = false;
  }
  {
    const std::lock_guard<std::mutex> lock(mu);
    done = true;
    if (pending) send_error(pending->connection, "the robot's HIL server is stopping");
  }
  doorman.join();
}

}  // namespace korevo::robot
