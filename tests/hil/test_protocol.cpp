// The HIL protocol's codec: every message round-trips, and anything
// malformed, oversized or inconsistent is refused with a reason.
#include <gtest/gtest.h>

#include "korevo/hil/protocol.hpp"

namespace korevo::hil {
namespace {

Message decode_ok(const std::vector<std::uint8_t>& b) {
  Message m;
  Error err;
  EXPECT_TRUE(decode_message(b.data(), b.size(), m, err)) << err.to_string();
  return m;
}

std::string refusal(const std::vector<std::uint8_t>& b) {
  Message m;
  Error err;
  EXPECT_FALSE(decode_message(b.data(), b.size(), m, err));
  EXPECT_FALSE(err.message.empty());
  return err.to_string();
}

TEST(HilProtocol, EveryMessageRoundTrips) {
  std::vector<std::uint8_t> b;
  Nonce nonce{};
  for (std::size_t i = 0; i < nonce.size(); ++i) nonce[i] = static_cast<std::uint8_t>(200 + i);
  encode_hello({160, 120, 3, "(ROOT (CoGH IMAGE) 0.1)", nonce}, b);
  Message m = decode_ok(b);
  ASSERT_EQ(m.type, Type::Hello);
  EXPECT_EQ(m.hello.nonce, nonce);
  EXPECT_EQ(m.hello.width, 160);
  EXPECT_EQ(m.hello.repeats, 3);
  EXPECT_EQ(m.hello.program, "(ROOT (CoGH IMAGE) 0.1)");

  b.clear();
  encode_ready({400'000'000, 10'000'000, "korevo-robot on armv5tel", 1500, nonce}, b);
  m = decode_ok(b);
  ASSERT_EQ(m.type, Type::Ready);
  EXPECT_EQ(m.ready.frame_budget_ms, 1500u);
  EXPECT_EQ(m.ready.nonce, nonce);
  EXPECT_EQ(m.ready.cpu_hz, 400'000'000);
  EXPECT_EQ(m.ready.clock_resolution_ns, 10'000'000u);
  EXPECT_EQ(m.ready.robot, "korevo-robot on armv5tel");

  // A frame is sent without its row padding.
  std::vector<std::uint8_t> padded(4 * 3);
  for (std::size_t i = 0; i < padded.size(); ++i) padded[i] = static_cast<std::uint8_t>(i);
  b.clear();
  encode_frame(42, 3, 3, padded.data(), 4, b);
  m = decode_ok(b);
  ASSERT_EQ(m.type, Type::Frame);
  EXPECT_EQ(m.frame.sequence, 42u);
  EXPECT_EQ(b.size(), kHeaderBytes + 8 + 9);
  EXPECT_EQ(m.frame.gray[3], 4);
  EXPECT_EQ(m.frame.gray[8], 10);

  b.clear();
  encode_answer({7, AnswerStatus::OverBudget, -65536 * 3, 19661, 123456789, 1000, 250'000}, b);
  m = decode_ok(b);
  ASSERT_EQ(m.type, Type::Answer);
  EXPECT_EQ(m.answer.status, AnswerStatus::OverBudget);
  EXPECT_EQ(m.answer.omega_q16, -65536 * 3);
  EXPECT_EQ(m.answer.v_q16, 19661);
  EXPECT_EQ(m.answer.cycles, 123456789);
  EXPECT_EQ(m.answer.program_ns, 250'000u);

  b.clear();
  encode_bye(b);
  EXPECT_EQ(decode_ok(b).type, Type::Bye);
  b.clear();
  encode_error("bad\nthing", b);
  m = decode_ok(b);
  EXPECT_EQ(m.error, "bad thing");  // no control characters reach a terminal
}

TEST(HilProtocol, MalformedMessagesAreRefused) {
  std::vector<std::uint8_t> hello;
  encode_hello({16, 12, 1, "(ROOT 0 0)"}, hello);
  auto with = [&](std::size_t at, std::uint8_t v) {
    auto b = hello;
    b[at] = v;
    return b;
  };
  EXPECT_NE(refusal(with(0, 'X')).find("magic"), std::string::npos);
  EXPECT_NE(refusal(with(4, 1)).find("version 1, this side speaks 2"), std::string::npos);
  EXPECT_NE(refusal(with(6, 9)).find("unknown message type 9"), std::string::npos);
  EXPECT_NE(refusal(with(7, 2)).find("unknown flags 2"), std::string::npos);
  // A tagged message must bring its tag (the codec carries it; Connection checks it).
  EXPECT_NE(refusal(with(7, kFlagTagged)).find("disagrees"), std::string::npos);
  auto tagged = with(7, kFlagTagged);
  tagged.resize(tagged.size() + kTagBytes, 0xab);
  EXPECT_EQ(decode_ok(tagged).hello.program, "(ROOT 0 0)");
  EXPECT_NE(refusal(with(11, 1)).find("bytes (allowed"), std::string::npos);  // length 16 MB
  EXPECT_NE(refusal(with(12, 0)).find("Hello: image 0x12"), std::string::npos);
  EXPECT_NE(refusal(with(16, 0)).find("repeats 0"), std::string::npos);
  EXPECT_NE(refusal(with(18, 1)).find("reserved"), std::string::npos);
  EXPECT_NE(refusal(with(hello.size() - 1, 0)).find("NUL"), std::string::npos);
  auto truncated = hello;
  truncated.pop_back();
  EXPECT_NE(refusal(truncated).find("disagrees"), std::string::npos);
  EXPECT_NE(refusal({'K', 'V'}).find("shorter"), std::string::npos);

  // A frame whose pixels do not fill its size, and one beyond the limits.
  std::vector<std::uint8_t> gray(16 * 12, 9), f;
  encode_frame(1, 16, 12, gray.data(), 16, f);
  auto short_frame = f;
  short_frame[12 + 4] = 17;  // claims 17 columns
  EXPECT_NE(refusal(short_frame).find("bytes for a 17x12 image"), std::string::npos);
  auto wide = f;
  wide[12 + 5] = 0x10;  // 4096 + 16 columns
  EXPECT_NE(refusal(wide).find("outside the interpreter's limits"), std::string::npos);

  // Fixed-size messages must have exactly their size.
  std::vector<std::uint8_t> bye;
  encode_bye(bye);
  bye[8] = 1;
  bye.push_back(0);
  EXPECT_NE(refusal(bye).find("Bye of 1 bytes"), std::string::npos);
  std::vector<std::uint8_t> answer;
  encode_answer({1, AnswerStatus::Ok, 0, 0, 0, 0, 0}, answer);
  answer[kHeaderBytes + 4] = 3;  // no such status
  EXPECT_NE(refusal(answer).find("bad status"), std::string::npos);
  std::vector<std::uint8_t> ready;
  encode_ready({400'000'000, 1, "r", 0, {}}, ready);
  EXPECT_NE(refusal(ready).find("frame budget of 0 ms"), std::string::npos);
}

}  // namespace
}  // namespace korevo::hil
