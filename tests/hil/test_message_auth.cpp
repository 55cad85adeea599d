// HIL message authentication without sockets: what a holder of the key
// sends verifies once, in order, in its own session and direction; a changed
// byte, a replay, a reflection, another session or another key does not.
// Built for both targets: under qemu it checks the robot's libsodium too.
#include <gtest/gtest.h>

#include <vector>

#include "korevo/hil/message_auth.hpp"

namespace korevo::hil {
namespace {

SharedKey key_of(std::uint8_t fill) {
  SharedKey k;
  k.bytes.fill(fill);
  return k;
}

struct Tagged {
  std::vector<std::uint8_t> message;  // header and payload
  std::uint8_t tag[kTagBytes] = {};
};

Tagged send(MessageAuth& from, const std::vector<std::uint8_t>& message) {
  Tagged t{message};
  from.tag(t.message.data(), t.message.data() + kHeaderBytes, t.message.size() - kHeaderBytes, t.tag);
  return t;
}

bool accepts(MessageAuth& to, const Tagged& t) {
  return to.verify(t.message.data(), t.message.data() + kHeaderBytes, t.message.size() - kHeaderBytes, t.tag);
}

// A session's opening: the desktop's Hello, the robot's Ready.
void open_session(MessageAuth& desktop, MessageAuth& robot) {
  std::vector<std::uint8_t> hello;
  encode_hello({16, 12, 1, "(ROOT 0 0)", desktop.own_nonce()}, hello);
  ASSERT_TRUE(accepts(robot, send(desktop, hello)));
  robot.set_peer_nonce(desktop.own_nonce());
  std::vector<std::uint8_t> ready;
  encode_ready({400'000'000, 1, "robot", 1000, robot.own_nonce()}, ready);
  ASSERT_TRUE(accepts(desktop, send(robot, ready)));
  desktop.set_peer_nonce(robot.own_nonce());
}

std::vector<std::uint8_t> frame_message(std::uint32_t sequence) {
  std::vector<std::uint8_t> gray(16 * 12, 5), b;
  encode_frame(sequence, 16, 12, gray.data(), 16, b);
  return b;
}

TEST(HilMessageAuth, TheKeysHoldersTalkInOrder) {
  const SharedKey key = key_of(1);
  MessageAuth desktop(key, Role::Desktop), robot(key, Role::Robot);
  EXPECT_NE(desktop.own_nonce(), robot.own_nonce());
  EXPECT_FALSE(robot.can_send());
  open_session(desktop, robot);
  for (std::uint32_t k = 1; k <= 3; ++k) {
    ASSERT_TRUE(accepts(robot, send(desktop, frame_message(k))));
    std::vector<std::uint8_t> answer;
    encode_answer({k, AnswerStatus::Ok, 0, 0, 0, 0, 0}, answer);
    ASSERT_TRUE(accepts(desktop, send(robot, answer)));
  }
}

TEST(HilMessageAuth, AlteredReplayedReflectedOrForeignMessagesAreRefused) {
  const SharedKey key = key_of(1);
  MessageAuth desktop(key, Role::Desktop), robot(key, Role::Robot);
  open_session(desktop, robot);
  const Tagged f1 = send(desktop, frame_message(1));

  Tagged altered = f1;
  altered.message[kHeaderBytes + 8] ^= 1;  // one pixel
  EXPECT_FALSE(accepts(robot, altered));
  Tagged bad_tag = f1;
  bad_tag.tag[0] ^= 0x80;
  EXPECT_FALSE(accepts(robot, bad_tag));
  EXPECT_TRUE(accepts(robot, f1));   // a refusal changed nothing
  EXPECT_FALSE(accepts(robot, f1));  // the same message again: a replay

  // Skipped or reordered: frame 3 before frame 2.
  const Tagged f2 = send(desktop, frame_message(2));
  const Tagged f3 = send(desktop, frame_message(3));
  EXPECT_FALSE(accepts(robot, f3));
  EXPECT_TRUE(accepts(robot, f2));
  EXPECT_TRUE(accepts(robot, f3));

  // Reflected: the robot's own message sent back to it.
  std::vector<std::uint8_t> answer;
  encode_answer({3, AnswerStatus::Ok, 0, 0, 0, 0, 0}, answer);
  EXPECT_FALSE(accepts(robot, send(robot, answer)));

  // A recorded frame played into a new session (a new robot nonce).
  MessageAuth desktop2(key, Role::Desktop), robot2(key, Role::Robot);
  open_session(desktop2, robot2);
  EXPECT_FALSE(accepts(robot2, f1));

  // Another key: the Hello already fails.
  MessageAuth stranger(key_of(2), Role::Desktop), robot3(key, Role::Robot);
  std::vector<std::uint8_t> hello;
  encode_hello({16, 12, 1, "(ROOT 0 0)", stranger.own_nonce()}, hello);
  EXPECT_FALSE(accepts(robot3, send(stranger, hello)));
}

}  // namespace
}  // namespace korevo::hil
