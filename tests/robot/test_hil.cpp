// HIL sessions on loopback in one process: the robot's server in a thread,
// the desktop's run (or a raw client) in the test. A whole run must agree
// bit for bit; malformed, out-of-order and lost connections must end the
// session with a reason, on both sides.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <memory>
#include <thread>

#include "hil_server.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/cameras.hpp"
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
    config::ConfigError err;
    ASSERT_TRUE(config::load_setup(std::string(KOREVO_SOURCE_DIR) + "/configs/korebot.toml", "", setup, err));
    std::string e;
    ASSERT_TRUE(hil::parse_endpoint("127.0.0.1:0", at, e));
    ASSERT_TRUE(listener.open(at, e)) << e;
    at.port = listener.port();
  }
  // Serves one session; `frames_then_close` > 0 drops the connection after
  // that many frames (a robot that dies).
  void serve(robot::HilServerOptions o = {}) {
    server = std::thread([this, o] {
      std::string e;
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
    std::string e;
    hil::Connection c = hil::Connection::connect(at, 2000, e);
    EXPECT_TRUE(c.is_open()) << e;
    return c;
  }
  static void send(hil::Connection& c, const std::vector<std::uint8_t>& b) {
    std::string e;
    ASSERT_TRUE(c.send(b, e)) << e;
  }
  static hil::Message receive(hil::Connection& c) {
    hil::Message m;
    std::string e;
    EXPECT_EQ(c.receive(m, 5000, e), hil::Received::Ok) << e;
    return m;
  }
  void hello(hil::Connection& c, const std::string& program = "(ROOT (CoGH IMAGE) 0.1)") {
    std::vector<std::uint8_t> b;
    hil::encode_hello({16, 12, 1, program}, b);
    send(c, b);
  }
  static void frame(hil::Connection& c, std::uint32_t seq, int w = 16, int h = 12) {
    std::vector<std::uint8_t> gray(static_cast<std::size_t>(w) * h), b;
    for (std::size_t i = 0; i < gray.size(); ++i) gray[i] = static_cast<std::uint8_t>(i * 7);
    hil::encode_frame(seq, w, h, gray.data(), w, b);
    send(c, b);
  }
};

TEST_F(HilTest, AWholeClosedLoopRunAgreesBitForBit) {
  serve();
  hil::Connection c = connect();
  const desktop::RobotModel robot = desktop::robot_model(setup.robot);
  const desktop::Scenario sn = desktop::make_scenario(3, 0);
  auto camera = desktop::make_view_camera("planar", sn.world, robot.camera);
  desktop::SimulationConfig sc;
  sc.seconds = 2;
  desktop::Simulation sim(sn.index, *camera, robot, desktop::ViewSettings{}, sc, sn.start, sn.seed);
  Program program;
  LoadError le;
  ASSERT_TRUE(load_program_file(std::string(KOREVO_SOURCE_DIR) + "/examples/reference-line-follower.kvp", program, le));
  auto interp = std::make_unique<Interpreter>(setup.profile);
  const desktop::HilReport r = desktop::run_hil(c, sim, program, *interp, robot, setup.robot.drive_limits(), {});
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

TEST_F(HilTest, AMalformedMessageMidRunIsRefusedAndTheSessionEnds) {
  serve();
  hil::Connection c = connect();
  hello(c);
  EXPECT_EQ(receive(c).type, hil::Type::Ready);
  frame(c, 1);
  EXPECT_EQ(receive(c).type, hil::Type::Answer);
  send(c, {'K', 'V', 'H', 'L', 1, 0, 3, 0, 0xFF, 0xFF, 0xFF, 0x7F});  // a Frame of 2 GB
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
    std::string e;
    hil::Connection c;
    for (int k = 0; k < 100 && !c.is_open(); ++k) c = listener.accept(100, e);
    hil::Message m;
    c.receive(m, 5000, e);
    std::vector<std::uint8_t> b;
    hil::encode_ready({400'000'000, 1, "dying robot"}, b);
    c.send(b, e);
    c.receive(m, 5000, e);  // the first frame, never answered
  });
  hil::Connection c = connect();
  const desktop::RobotModel robot = desktop::robot_model(setup.robot);
  const desktop::Scenario sn = desktop::make_scenario(3, 0);
  auto camera = desktop::make_view_camera("planar", sn.world, robot.camera);
  desktop::Simulation sim(sn.index, *camera, robot, desktop::ViewSettings{}, desktop::SimulationConfig{}, sn.start,
                          sn.seed);
  Program program;
  LoadError le;
  ASSERT_TRUE(parse_expression("(ROOT 0 0)", program, le));
  auto interp = std::make_unique<Interpreter>(setup.profile);
  desktop::HilOptions o;
  o.answer_timeout_ms = 3000;
  const desktop::HilReport r = desktop::run_hil(c, sim, program, *interp, robot, setup.robot.drive_limits(), o);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.error.find("waiting for Answer"), std::string::npos) << r.error;
  EXPECT_TRUE(r.steps.empty());
}

}  // namespace
}  // namespace korevo
