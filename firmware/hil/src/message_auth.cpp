#include "korevo/hil/message_auth.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace korevo::hil {
namespace {

static_assert(crypto_auth_hmacsha512256_BYTES == kTagBytes);
static_assert(crypto_auth_hmacsha512256_KEYBYTES == kKeyBytes);
static_assert(crypto_auth_BYTES == kTagBytes && crypto_auth_KEYBYTES == kKeyBytes);

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool fail(Error& err, const std::string& path, const std::string& why) {
  err = Error{path, 0, 0, why};
  return false;
}

}  // namespace

bool load_shared_key(const std::string& path, SharedKey& out, Error& err) {
  if (sodium_init() < 0) return fail(err, path, "libsodium could not be initialised");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return fail(err, path, std::string("cannot open the key: ") + std::strerror(errno));
  struct stat st {};
  char text[80];
  ssize_t n = -1;
  bool ok = ::fstat(fd, &st) == 0;
  if (ok && !S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(err, path, "not a regular file");
  }
  if (ok && (st.st_mode & 077) != 0) {
    ::close(fd);
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return fail(err, path, std::string("the key may be read by others (mode ") + mode + "): chmod 600 " + path);
  }
  if (ok) n = ::read(fd, text, sizeof text);
  ::close(fd);
  if (!ok || n < 0) return fail(err, path, std::string("cannot read the key: ") + std::strerror(errno));
  std::size_t len = static_cast<std::size_t>(n);
  if (len > 0 && text[len - 1] == '\n') --len;
  if (len > 0 && text[len - 1] == '\r') --len;
  bool good = len == 2 * kKeyBytes;
  for (std::size_t i = 0; good && i < kKeyBytes; ++i) {
    const int hi = hex_digit(text[2 * i]), lo = hex_digit(text[2 * i + 1]);
    good = hi >= 0 && lo >= 0;
    if (good) out.bytes[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  sodium_memzero(text, sizeof text);
  if (!good)
    return fail(err, path,
                "expected 64 hexadecimal digits (32 bytes) and at most a newline; make one with\n"
                "  od -An -N32 -tx1 /dev/urandom | tr -d ' \\n' > KEY && chmod 600 KEY");
  return true;
}

MessageAuth::MessageAuth(const SharedKey& key, Role role) : shared_(key), role_(role) {
  if (sodium_init() < 0) std::abort();  // cannot happen once load_shared_key succeeded
  randombytes_buf(own_nonce_.data(), own_nonce_.size());
  if (role_ == Role::Desktop) {
    send_key_ = shared_.bytes;  // the Hello: no robot nonce yet
    receive_key_ = derive("robot->desktop", own_nonce_);
    can_send_ = true;
  } else {
    receive_key_ = shared_.bytes;  // the Hello
  }
}

void MessageAuth::set_peer_nonce(const Nonce& peer) {
  send_key_ = derive(role_ == Role::Desktop ? "desktop->robot" : "robot->desktop", peer);
  can_send_ = true;
}

MessageAuth::Key MessageAuth::derive(const char* direction, const Nonce& nonce) const {
  std::uint8_t message[32 + kNonceBytes] = {};
  const std::size_t n = std::strlen(direction);
  std::memcpy(message, "korevo-hil 2 ", 13);
  std::memcpy(message + 13, direction, n);
  std::memcpy(message + 13 + n, nonce.data(), nonce.size());
  Key k{};
  crypto_auth(k.data(), message, 13 + n + nonce.size(), shared_.bytes.data());
  return k;
}

void MessageAuth::compute(const Key& k, std::uint64_t counter, const std::uint8_t* head, const std::uint8_t* payload,
                          std::size_t n, std::uint8_t* out) {
  std::uint8_t c[8];
  for (int i = 0; i < 8; ++i) c[i] = static_cast<std::uint8_t>(counter >> (8 * i));
  crypto_auth_hmacsha512256_state st;
  crypto_auth_hmacsha512256_init(&st, k.data(), k.size());
  crypto_auth_hmacsha512256_update(&st, c, sizeof c);
  crypto_auth_hmacsha512256_update(&st, head, kHeaderBytes);
  crypto_auth_hmacsha512256_update(&st, payload, n);
  crypto_auth_hmacsha512256_final(&st, out);
}

void MessageAuth::tag(const std::uint8_t* head, const std::uint8_t* payload, std::size_t n, std::uint8_t* out) {
  compute(send_key_, sent_++, head, payload, n, out);
}

bool MessageAuth::verify(const std::uint8_t* head, const std::uint8_t* payload, std::size_t n,
                         const std::uint8_t* tag) {
  std::uint8_t expected[kTagBytes];
  compute(receive_key_, received_, head, payload, n, expected);
  if (sodium_memcmp(expected, tag, kTagBytes) != 0) return false;
  // The robot's first message in was the Hello, under the shared key; the
  // rest come under the key of its own nonce, sent in Ready.
  if (role_ == Role::Robot && received_ == 0) receive_key_ = derive("desktop->robot", own_nonce_);
  ++received_;
  return true;
}

}  // namespace korevo::hil
