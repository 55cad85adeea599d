// HIL sessions on loopback in one process: the robot's server in a thread,
// the desktop's run (or a raw client) in the test. A whole run must agree
// bit for bit; malformed, out-of-order and lost connections must end the
// session with a reason, on both sides.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <thread>

#include "hil_server.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/twin.hpp"
#include "korevo/desktop/hil_run.hpp"
#include "korevo/desktop/run.hpp"
#include "robot_run.hpp"

namespace korevo {
namespace {

struct HilTest : ::testing::Test {
  config::RobotSetup setup;
  hil::Listener listener;
  hil::Endpoint at;
  robot::HilSessionReport served;
  std::thread server;

  void SetUp() override {
    Error err;
    ASSERT_TRUE(config::load_setup(std::string(KOREVO_SOURCE_DIR "/configs/korebot.toml"), "", setup, err));
    Error e;
    ASSERT_TRUE(hil::parse_endpoint("127.0.0.1:0", at, e));
    ASSERT_TRUE(listener.open(at, e)) << e.to_string();
    at.port = listener.port();
  }
  // Serves one session; `frames_then_close` > 0 drops the connection after
  // that many frames (a robot that dies).
  void serve(robot::HilServerOptions o = {}) {
    server = std::thread([this, o] {
      Error e;
      hil::Connection c;
      for (int k = 0; k < 100 && !c.is_open(); ++k) c = listener.accept(100, e);
      auto interp = std::make_unique<Interpreter>(setup.profile);
      served = robot::serve_hil_session(c, *interp, o);
    });
  }
  void TearDown() override {
    if (server.joinable()) server.join();
  }
  hil::Connection connect() {
    Error e;
    hil::Connection c = hil::Connection::connect(at, 2000, e);
    EXPECT_TRUE(c.is_open()) << e.to_string();
    return c;
  }
  static void send(hil::Connection& c, const std::vector<std::uint8_t>& b) {
    Error e;
    ASSERT_TRUE(c.send(b, e)) << e.to_string();
  }
  static hil::Message receive(hil::Connection& c) {
    hil::Message m;
    Error e;
    EXPECT_EQ(c.receive(m, 5000, e), hil::Received::Ok) << e.to_string();
    return m;
  }
  void hello(hil::Connection& c, const std::string& program = "(ROOT (CoGH IMAGE) 0.1)", int repeats = 1, int w = 16,
             int h = 12) {
    std::vector<std::uint8_t> b;
    hil::Hello hm{
        static_cast<std::uint16_t>(w), static_cast<std::uint16_t>(h), static_cast<std::uint16_t>(repeats), program, {}};
    if (c.auth()) hm.nonce = c.auth()->own_nonce();
    hil::encode_hello(hm, b);
    send(c, b);
  }
  // The whole server (the doorman included), for `sessions` sessions.
  void run_server(robot::HilServerOptions o, int sessions) {
    server = std::thread([this, o, sessions] {
      auto interp = std::make_unique<Interpreter>(setup.profile);
      robot::run_hil_server(listener, *interp, o, sessions, stderr);
    });
  }
  // A closed-loop run of `program` (default: the reference controller) for
  // `seconds` of robot time.
  desktop::HilReport closed_loop(hil::Connection& c, double seconds = 1, const Program* program = nullptr,
                                 const desktop::HilOptions& o = {}) {
    desktop::SimulationConfig sc;
    sc.seconds = seconds;
    const desktop::Twin twin(setup.robot, desktop::WorldConfig{}, desktop::Stage::Gray, sc);
    const desktop::Scenario sn = twin.scenario(3, 0);
    auto camera = twin.camera(sn.world);
    desktop::Simulation sim = twin.new_simulation(sn, *camera);
    Program reference;
    Error le;
    if (!program) {
      EXPECT_TRUE(files::load_program_file(std::string(KOREVO_SOURCE_DIR "/examples/reference-line-follower.kvp"),
                                           reference, le));
      program = &reference;
    }
    auto interp = std::make_unique<Interpreter>(setup.profile);
    return desktop::run_hil(c, sim, *program, *interp, o);
  }
  static hil::SharedKey key_of(std::uint8_t fill) {
    hil::SharedKey k;
    k.bytes.fill(fill);
    return k;
  }
  static void frame(hil::Connection& c, std::uint32_t seq, int w = 16, int h = 12) {
    std::vector<std::uint8_t> gray(static_cast<std::size_t>(w) * h), b;
    for (std::size_t i = 0; i < gray.size(); ++i) gray[i] = static_cast<std::uint8_t>(i * 7);
    hil::encode_frame(seq, w, h, gray.data(), w, b);
    send(c, b);
  }
  void expect_one_step_a_frame(const char* program, int a, int b, int c, int d);
};

TEST_F(HilTest, AWholeClosedLoopRunAgreesBitForBit) {
  serve();
  hil::Connection c = connect();
  const desktop::HilReport r = closed_loop(c, 2);
  ASSERT_TRUE(r.completed) << r.error;
  server.join();
  EXPECT_TRUE(served.completed) << served.ended_by;
  ASSERT_GE(r.steps.size(), 50u);
  EXPECT_EQ(served.frames, r.steps.size());
  bool turned = false;
  for (const desktop::HilStep& s : r.steps) {
    EXPECT_TRUE(s.identical) << "frame " << s.sequence;
    EXPECT_TRUE(s.cycles_equal) << "frame " << s.sequence;
    EXPECT_GT(s.program_ns, 0u);
    turned = turned || s.omega_q16 != r.steps.front().omega_q16;
  }
  EXPECT_TRUE(turned) << "the closed loop changed what the camera saw";
  EXPECT_EQ(r.robot.cpu_hz, setup.profile.cpu_hz);
}

// The state primitives' registers and the last outputs live on the robot
// for the session: each frame advances them once, however many repeats time
// it. Frame k (from 1) must answer omega = a k + b, V = c k + d.
void HilTest::expect_one_step_a_frame(const char* program, int a, int b, int c, int d) {
  serve();
  hil::Connection conn = connect();
  hello(conn, program, 3);
  EXPECT_EQ(receive(conn).type, hil::Type::Ready);
  for (std::int32_t k = 1; k <= 3; ++k) {
    frame(conn, static_cast<std::uint32_t>(k));
    const hil::Message m = receive(conn);
    ASSERT_EQ(m.type, hil::Type::Answer);
    EXPECT_EQ(m.answer.omega_q16, (a * k + b) * kOne) << program << ", frame " << k;
    EXPECT_EQ(m.answer.v_q16, (c * k + d) * kOne) << program << ", frame " << k;
  }
  std::vector<std::uint8_t> bye;
  hil::encode_bye(bye);
  send(conn, bye);
  EXPECT_EQ(receive(conn).type, hil::Type::Bye);
  server.join();
  EXPECT_TRUE(served.completed) << served.ended_by;
}

TEST_F(HilTest, StateAdvancesOnceAFrameWhateverTheRepeats) {
  expect_one_step_a_frame("(ROOT (WRITE 0 (ADD (READ 0) 1)) (READ 0))", 1, 0, 1, -1);
}

TEST_F(HilTest, LastOutputsAdvanceOnceAFrameWhateverTheRepeats) {
  expect_one_step_a_frame("(ROOT (ADD LASTOMEGA 1) (MUL LASTOMEGA 2))", 1, 0, 2, -2);
}

TEST_F(HilTest, AClosedLoopRunOfAStateProgramAgreesBitForBit) {
  serve();
  hil::Connection c = connect();
  // A low-pass filtered steering: omega depends on every frame before.
  Program program;
  Error le;
  ASSERT_TRUE(parse_expression(
      "(ROOT (WRITE 1 (ADD (MUL (READ 1) 0.75) (MUL -0.5 (SUB (CoGH (THRESH IMAGE 90)) 0.5)))) 0.1)", program, le))
      << le.to_string();
  desktop::HilOptions o;
  o.repeats = 2;
  const desktop::HilReport r = closed_loop(c, 1, &program, o);
  ASSERT_TRUE(r.completed) << r.error;
  server.join();
  ASSERT_GE(r.steps.size(), 20u);
  std::set<std::int32_t> omegas;
  for (const desktop::HilStep& s : r.steps) {
    EXPECT_TRUE(s.identical) << "frame " << s.sequence;
    omegas.insert(s.omega_q16);
  }
  EXPECT_GT(omegas.size(), 5u);
}

TEST_F(HilTest, AMalformedMessageMidRunIsRefusedAndTheSessionEnds) {
  serve();
  hil::Connection c = connect();
  hello(c);
  EXPECT_EQ(receive(c).type, hil::Type::Ready);
  frame(c, 1);
  EXPECT_EQ(receive(c).type, hil::Type::Answer);
  send(c, {'K', 'V', 'H', 'L', 2, 0, 3, 0, 0xFF, 0xFF, 0xFF, 0x7F});  // a Frame of 2 GB
  const hil::Message m = receive(c);
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("malformed message: Frame of"), std::string::npos) << m.error;
  server.join();
  EXPECT_FALSE(served.completed);
  EXPECT_EQ(served.frames, 1u);
}

TEST_F(HilTest, FramesOutOfOrderOrOfTheWrongSizeAreRefused) {
  serve();
  hil::Connection c = connect();
  hello(c);
  receive(c);
  frame(c, 5);
  receive(c);
  frame(c, 3);
  const hil::Message m = receive(c);
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("out of order"), std::string::npos) << m.error;
  server.join();

  serve();
  hil::Connection d = connect();
  hello(d);
  receive(d);
  frame(d, 1, 20, 12);
  const hil::Message m2 = receive(d);
  ASSERT_EQ(m2.type, hil::Type::Error);
  EXPECT_NE(m2.error.find("the Hello said 16x12"), std::string::npos) << m2.error;
}

TEST_F(HilTest, ABadProgramOrAFrameBeforeHelloIsRefused) {
  serve();
  hil::Connection c = connect();
  hello(c, "(ROOT (CoGH IMAGE)");
  hil::Message m = receive(c);
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("program: Hello:1:"), std::string::npos) << m.error;
  server.join();

  serve();
  hil::Connection d = connect();
  frame(d, 1);
  m = receive(d);
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("expected Hello, got Frame"), std::string::npos) << m.error;
}

TEST_F(HilTest, ALostDesktopEndsTheRobotsSessionCleanly) {
  serve();
  {
    hil::Connection c = connect();
    hello(c);
    receive(c);
    frame(c, 1);
    receive(c);
    frame(c, 2);
  }  // closed with an answer unread
  server.join();
  EXPECT_FALSE(served.completed);
  EXPECT_NE(served.ended_by.find("connection lost"), std::string::npos) << served.ended_by;
}

TEST_F(HilTest, AStopSignalEndsAWaitingSessionPromptly) {
  serve();
  hil::Connection c = connect();
  hello(c);
  receive(c);
  const auto t0 = std::chrono::steady_clock::now();
  robot::request_stop(SIGINT);  // what the handler does
  server.join();
  robot::install_stop_handlers();  // clears the flag for the other tests
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
  EXPECT_NE(served.ended_by.find("stopped"), std::string::npos) << served.ended_by;
  const hil::Message m = receive(c);
  ASSERT_EQ(m.type, hil::Type::Error);
}

TEST_F(HilTest, ALostRobotEndsTheDesktopsRunWithAReason) {
  // A robot that answers Ready and then dies.
  server = std::thread([this] {
    Error e;
    hil::Connection c;
    for (int k = 0; k < 100 && !c.is_open(); ++k) c = listener.accept(100, e);
    hil::Message m;
    c.receive(m, 5000, e);
    std::vector<std::uint8_t> b;
    hil::encode_ready({400'000'000, 1, "dying robot", 60'000, {}}, b);
    c.send(b, e);
    c.receive(m, 5000, e);  // the first frame, never answered
  });
  hil::Connection c = connect();
  const desktop::Twin twin(setup.robot, desktop::WorldConfig{});
  const desktop::Scenario sn = twin.scenario(3, 0);
  auto camera = twin.camera(sn.world);
  desktop::Simulation sim = twin.new_simulation(sn, *camera);
  Program program;
  Error le;
  ASSERT_TRUE(parse_expression("(ROOT 0 0)", program, le));
  auto interp = std::make_unique<Interpreter>(setup.profile);
  desktop::HilOptions o;
  o.answer_timeout_ms = 3000;
  const desktop::HilReport r = desktop::run_hil(c, sim, program, *interp, o);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.error.find("waiting for Answer"), std::string::npos) << r.error;
  EXPECT_TRUE(r.steps.empty());
}

// Twelve chained 7x7 medians of an input wider than a byte (the 16-bit
// route), repeated kSlowRepeats times: slow enough a frame to be stopped or
// abandoned mid-frame (about 2 s on a desktop; minutes on the ARM).
const char* const kSlowProgram =
    "(ROOT (MMEAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MEDIAN (MUL "
    "IMAGE 300) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9) 0.9)) 0)";
constexpr int kSlowRepeats = hil::kMaxRepeats;

TEST_F(HilTest, ASecondClientIsToldAtOnceThatTheRobotIsBusy) {
  run_server({}, 1);
  hil::Connection first = connect();
  hello(first);
  ASSERT_EQ(receive(first).type, hil::Type::Ready);
  const auto t0 = std::chrono::steady_clock::now();
  hil::Connection second = connect();
  const hil::Message m = receive(second);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("busy"), std::string::npos) << m.error;
  // The first session goes on undisturbed.
  frame(first, 1);
  EXPECT_EQ(receive(first).type, hil::Type::Answer);
  std::vector<std::uint8_t> b;
  hil::encode_bye(b);
  send(first, b);
  EXPECT_EQ(receive(first).type, hil::Type::Bye);
}

TEST_F(HilTest, ASessionEndsAtItsTimeLimitHoweverOftenFramesCome) {
  robot::HilServerOptions o;
  o.session_limit_ms = 1200;
  serve(o);
  hil::Connection c = connect();
  hello(c);
  receive(c);
  const auto t0 = std::chrono::steady_clock::now();
  hil::Message m;
  for (std::uint32_t k = 1; k < 100; ++k) {
    frame(c, k);
    m = receive(c);
    if (m.type != hil::Type::Answer) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("time limit (1 s)"), std::string::npos) << m.error;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
}

TEST_F(HilTest, AFrameOverItsBudgetIsAbandonedAndAnsweredAsSuch) {
  robot::install_stop_handlers();  // the budget's alarm handler
  robot::HilServerOptions o;
  o.frame_budget_ms = 100;
  serve(o);
  hil::Connection c = connect();
  hello(c, kSlowProgram, kSlowRepeats, 160, 120);
  EXPECT_EQ(receive(c).ready.frame_budget_ms, 100u);
  const auto t0 = std::chrono::steady_clock::now();
  frame(c, 1, 160, 120);
  const hil::Message m = receive(c);
  const auto took = std::chrono::steady_clock::now() - t0;
  ASSERT_EQ(m.type, hil::Type::Answer);
  EXPECT_EQ(m.answer.status, hil::AnswerStatus::OverBudget);
  EXPECT_EQ(m.answer.omega_q16, 0);
  EXPECT_LT(took, std::chrono::seconds(2));
  // The session goes on: the next frame is abandoned the same way.
  frame(c, 2, 160, 120);
  EXPECT_EQ(receive(c).answer.status, hil::AnswerStatus::OverBudget);
  std::vector<std::uint8_t> b;
  hil::encode_bye(b);
  send(c, b);
  server.join();
  EXPECT_TRUE(served.completed);
  EXPECT_EQ(served.over_budget, 2u);
}

TEST_F(HilTest, AStopSignalMidFrameAndMidRepeatEndsTheSessionWithinHalfASecond) {
  robot::install_stop_handlers();
  serve();
  hil::Connection c = connect();
  hello(c, kSlowProgram, kSlowRepeats, 160, 120);
  receive(c);
  frame(c, 1, 160, 120);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  robot::request_stop(SIGTERM);
  const hil::Message m = receive(c);
  const auto took = std::chrono::steady_clock::now() - t0;
  server.join();
  robot::install_stop_handlers();  // clears the flag for the other tests
  ASSERT_EQ(m.type, hil::Type::Error);
  EXPECT_NE(m.error.find("stopped"), std::string::npos) << m.error;
  EXPECT_LT(took, std::chrono::milliseconds(500));
}

TEST_F(HilTest, WithASharedKeyAWholeRunIsAuthenticatedAndAgrees) {
  robot::HilServerOptions o;
  const hil::SharedKey key = key_of(7);
  o.key = &key;
  run_server(o, 1);
  hil::Connection c = connect();
  c.use_key(key, hil::Role::Desktop);
  const desktop::HilReport r = closed_loop(c);
  ASSERT_TRUE(r.completed) << r.error;
  ASSERT_GE(r.steps.size(), 5u);
  for (const desktop::HilStep& s : r.steps) EXPECT_TRUE(s.identical);
}

TEST_F(HilTest, AClientWithoutTheKeyOrWithAnotherIsRefused) {
  robot::HilServerOptions o;
  const hil::SharedKey key = key_of(7), other = key_of(8);
  o.key = &key;
  run_server(o, 1);
  {
    hil::Connection c = connect();  // no key
    const desktop::HilReport r = closed_loop(c);
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.error.find("unauthenticated Hello: this side requires the shared key"), std::string::npos) << r.error;
    EXPECT_TRUE(r.steps.empty());
  }
  {
    hil::Connection c = connect();
    c.use_key(other, hil::Role::Desktop);
    const desktop::HilReport r = closed_loop(c);
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.error.find("(unauthenticated) refused"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("does not verify"), std::string::npos) << r.error;
  }
  // Neither took the session: the key's holder has it.
  hil::Connection c = connect();
  c.use_key(key, hil::Role::Desktop);
  const desktop::HilReport r = closed_loop(c);
  EXPECT_TRUE(r.completed) << r.error;
}

// 300 strangers that connect and send nothing, or half a Hello, some of
// them while the key's holder connects: it has its Ready within a second,
// and its whole run, while the silent ones are dropped.
TEST_F(HilTest, StrangersThatSendNothingNeverKeepAKeyedClientWaiting) {
  robot::HilServerOptions o;
  const hil::SharedKey key = key_of(7);
  o.key = &key;
  run_server(o, 1);
  std::vector<hil::Connection> strangers;
  auto stranger = [&](int k) {
    Error e;
    hil::Connection s = hil::Connection::connect(at, 2000, e);
    if (!s.is_open()) return;
    if (k % 3 == 0) {  // half a Hello, never finished
      std::vector<std::uint8_t> b;
      hil::encode_hello(hil::Hello{16, 12, 1, "(ROOT (CoGH IMAGE) 0.1)", {}}, b);
      b.resize(b.size() / 2);
      s.send(b, e);
    }
    strangers.push_back(std::move(s));
  };
  for (int k = 0; k < 200; ++k) stranger(k);
  std::thread more([&] {
    for (int k = 200; k < 300; ++k) stranger(k);
  });
  const auto t0 = std::chrono::steady_clock::now();
  hil::Connection c = connect();
  c.use_key(key, hil::Role::Desktop);
  hello(c);
  const hil::Message ready = receive(c);
  const auto waited = std::chrono::steady_clock::now() - t0;
  more.join();
  ASSERT_EQ(ready.type, hil::Type::Ready) << ready.error;
  EXPECT_LT(waited, std::chrono::seconds(1))
      << std::chrono::duration_cast<std::chrono::milliseconds>(waited).count() << " ms";
  c.auth()->set_peer_nonce(ready.ready.nonce);
  frame(c, 1);
  EXPECT_EQ(receive(c).type, hil::Type::Answer);
  std::vector<std::uint8_t> b;
  hil::encode_bye(b);
  send(c, b);
  EXPECT_EQ(receive(c).type, hil::Type::Bye);
  EXPECT_EQ(strangers.size(), 300u);
}

TEST_F(HilTest, ARobotWithoutAKeyTellsAKeyedDesktopWhy) {
  run_server({}, 1);
  hil::Connection c = connect();
  c.use_key(key_of(7), hil::Role::Desktop);
  const desktop::HilReport r = closed_loop(c);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.error.find("give this side the same key"), std::string::npos) << r.error;
}

TEST(HilKeyFile, OnlyAPrivateFileOf64HexDigitsIsAKey) {
  const std::string path = ::testing::TempDir() + "/korevo-hil.key";
  auto write = [&](const std::string& text, mode_t mode) {
    std::remove(path.c_str());
    std::ofstream(path) << text;
    chmod(path.c_str(), mode);
  };
  hil::SharedKey k;
  Error err;
  write(std::string(64, 'a') + "\n", 0600);
  ASSERT_TRUE(hil::load_shared_key(path, k, err)) << err.to_string();
  EXPECT_EQ(k.bytes[0], 0xaa);
  write(std::string(64, 'a'), 0644);
  EXPECT_FALSE(hil::load_shared_key(path, k, err));
  EXPECT_NE(err.to_string().find("read by others (mode 0644): chmod 600"), std::string::npos) << err.to_string();
  write(std::string(63, 'a'), 0600);
  EXPECT_FALSE(hil::load_shared_key(path, k, err));
  EXPECT_NE(err.to_string().find("64 hexadecimal digits"), std::string::npos) << err.to_string();
  write(std::string(63, 'a') + "g", 0600);
  EXPECT_FALSE(hil::load_shared_key(path, k, err));
  EXPECT_FALSE(hil::load_shared_key(path + ".missing", k, err));
  EXPECT_NE(err.to_string().find("cannot open the key"), std::string::npos) << err.to_string();
  std::remove(path.c_str());
}

TEST(HilListen, OnlyOneUnicastAddressMayBeListenedOn) {
  hil::Endpoint e;
  Error err;
  for (const char* bad : {"0.0.0.0:17072", "255.255.255.255:17072", "224.0.0.1:17072", "240.0.0.1:17072"}) {
    ASSERT_TRUE(hil::parse_endpoint(bad, e, err)) << bad;
    hil::Listener l;
    EXPECT_FALSE(l.open(e, err)) << bad;
    EXPECT_FALSE(err.message.empty());
  }
  for (const char* bad : {"127.0.0.1:+17072", "127.0.0.1: 17073", "127.0.0.1:-0", "127.0.0.1:65536", "127.0.0.1:0x10",
                          "127.0.0.1:", "127.0.0.1:000017072"})
    EXPECT_FALSE(hil::parse_endpoint(bad, e, err)) << bad;
  ASSERT_TRUE(hil::parse_endpoint("127.0.0.1:0", e, err));
  EXPECT_TRUE(hil::is_listenable(e.address, err)) << err.to_string();
}

}  // namespace
}  // namespace korevo
