#pragma once
// A shared key that authenticates every HIL message (docs/calibration.md,
// "Trust"). Each message carries HMAC-SHA-512-256 (libsodium's crypto_auth)
// of a per-direction counter, its header and its payload. The keys are
// derived per session and per direction from the shared key and the
// receiving side's fresh nonce, so a recorded session cannot be replayed,
// reordered or reflected. Only the desktop's Hello is tagged with the shared
// key itself (the robot has sent no nonce yet): replayed, it earns a Ready
// and nothing more, since the Frames that follow need the new nonce.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "korevo/hil/protocol.hpp"

namespace korevo::hil {

inline constexpr std::size_t kKeyBytes = 32;
struct SharedKey {
  std::array<std::uint8_t, kKeyBytes> bytes{};
};

// A key file: 64 hexadecimal digits (32 bytes) and an optional newline,
// which nobody but its owner may read (mode 0600 or stricter, as ssh asks of
// private keys). False with `err` naming the file and what is wrong.
bool load_shared_key(const std::string& path, SharedKey& out, Error& err);

enum class Role : std::uint8_t { Desktop, Robot };

class MessageAuth {
 public:
  MessageAuth(const SharedKey& key, Role role);
  // This side's nonce, for its Hello or Ready.
  const Nonce& own_nonce() const { return own_nonce_; }
  // The peer's nonce, from its Hello or Ready: keys what this side sends.
  void set_peer_nonce(const Nonce& peer);
  // Whether this side can tag yet (the robot cannot before the Hello).
  bool can_send() const { return can_send_; }
  // The tag of the next message sent: `head` (kHeaderBytes) then `payload`.
  void tag(const std::uint8_t* head, const std::uint8_t* payload, std::size_t n, std::uint8_t* out);
  // Checks the tag of the next message received; a good one advances the
  // counter, a bad one leaves everything as it was.
  bool verify(const std::uint8_t* head, const std::uint8_t* payload, std::size_t n, const std::uint8_t* tag);

 private:
  using Key = std::array<std::uint8_t, kKeyBytes>;
  Key derive(const char* direction, const Nonce& nonce) const;
  static void compute(const Key& k, std::uint64_t counter, const std::uint8_t* head, const std::uint8_t* payload,
                      std::size_t n, std::uint8_t* out);

  SharedKey shared_;
  Role role_;
  Nonce own_nonce_{};
  Key send_key_{}, receive_key_{};
  std::uint64_t sent_ = 0, received_ = 0;
  bool can_send_ = false;
};

}  // namespace korevo::hil
