#pragma once
// The HIL protocol over TCP (POSIX sockets; both ends are Linux). A
// Connection sends whole messages and receives one at a time within a
// deadline; its receive buffer is sized once to the protocol's largest
// payload. Addresses are numeric IPv4, so the statically linked robot
// program needs no name service.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "korevo/hil/message_auth.hpp"
#include "korevo/hil/protocol.hpp"

namespace korevo::hil {

struct Endpoint {
  std::uint32_t address = 0;  // host byte order
  std::uint16_t port = 0;
};
// "A.B.C.D:PORT" (the port in decimal digits, 0 to 65535); false with `err`
// naming what is wrong.
bool parse_endpoint(std::string_view text, Endpoint& out, Error& err);
// Whether a server may listen on `address`: one unicast address, not the
// wildcard 0.0.0.0, a broadcast (limited, or of one of this machine's
// interfaces), multicast or reserved one. False with `err` saying why.
bool is_listenable(std::uint32_t address, Error& err);
std::string to_string(const Endpoint& e);

enum class Received : std::uint8_t {
  Ok,
  Timeout,    // nothing whole within the deadline
  Closed,     // the peer closed or the connection broke
  Malformed,  // refused by the decoder: the connection must be closed
};

class Connection {
 public:
  Connection() = default;
  explicit Connection(int fd);
  ~Connection();
  Connection(Connection&& o) noexcept;
  Connection& operator=(Connection&& o) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  static Connection connect(const Endpoint& to, int timeout_ms, Error& err);
  bool is_open() const { return fd_ >= 0; }
  // From now on every message sent is tagged, and every message received
  // must carry a good tag (message_auth.hpp) or be an untagged Error, which
  // is delivered with `authenticated` false.
  void use_key(const SharedKey& key, Role role) { auth_ = std::make_unique<MessageAuth>(key, role); }
  MessageAuth* auth() { return auth_.get(); }
  // One encoded message, whole (tagged on a keyed connection once this side
  // can tag); false if the connection broke (no SIGPIPE).
  bool send(const std::vector<std::uint8_t>& message, Error& err);
  // One message; a Frame's pixels point into this connection's buffer and
  // stay valid until the next receive. Timeout: nothing arrived within
  // timeout_ms, or a signal came before anything did. A message once begun
  // gets 5 s more to arrive whole; one that does not is Malformed, as is a
  // bad tag, a tag on a connection without a key, or an untagged message
  // other than Error on a connection with one.
  Received receive(Message& out, int timeout_ms, Error& err);
  // The same without waiting: reads what has arrived and returns Ok once a
  // message is whole, Timeout while it is not (what came so far is kept
  // for the next call). For a server that watches many connections at once.
  Received receive_available(Message& out, Error& err);
  // The socket, to wait on with poll(); -1 when closed.
  int fd() const { return fd_; }
  void close();

 private:
  // Decodes and checks the message held whole in buffer_.
  Received decode(Message& out, Error& err);

  int fd_ = -1;
  // The message being received: header, payload, tag, in arrival order.
  std::vector<std::uint8_t> buffer_;
  std::size_t have_ = 0, need_ = kHeaderBytes;
  Header header_{};
  std::unique_ptr<MessageAuth> auth_;
};

// A listening socket bound to exactly the address given, which must pass
// is_listenable (port 0: any free port, see port()).
class Listener {
 public:
  Listener() = default;
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  bool open(const Endpoint& at, Error& err);
  std::uint16_t port() const { return port_; }
  // A connection, or a closed one after timeout_ms (or on EINTR, so a
  // signal flag can be checked between calls).
  Connection accept(int timeout_ms, Error& err);
  int fd() const { return fd_; }  // to wait on with poll()

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace korevo::hil
