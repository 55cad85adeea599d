#include "korevo/hil/connection.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace korevo::hil {
namespace {

std::int64_t now_ms() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t{t.tv_sec} * 1000 + t.tv_nsec / 1'000'000;
}

sockaddr_in socket_address(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  a.sin_addr.s_addr = htonl(e.address);
  return a;
}

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

bool parse_endpoint(std::string_view text, Endpoint& out, std::string& err) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) return err = "'" + std::string(text) + "': expected ADDRESS:PORT", false;
  const std::string host(text.substr(0, colon)), port(text.substr(colon + 1));
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1)
    return err = "'" + host + "' is not a numeric IPv4 address (such as 192.168.1.20)", false;
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end || p < 0 || p > 65535) return err = "'" + port + "' is not a port (0 to 65535)", false;
  out.address = ntohl(a.s_addr);
  out.port = static_cast<std::uint16_t>(p);
  return true;
}

std::string to_string(const Endpoint& e) {
  in_addr a{};
  a.s_addr = htonl(e.address);
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(e.port);
}

Connection::Connection(int fd) : fd_(fd) { buffer_.resize(kMaxPayloadBytes); }
Connection::~Connection() { close(); }
Connection::Connection(Connection&& o) noexcept : fd_(o.fd_), buffer_(std::move(o.buffer_)) { o.fd_ = -1; }
Connection& Connection::operator=(Connection&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_, o.fd_ = -1;
    buffer_ = std::move(o.buffer_);
  }
  return *this;
}

void Connection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Connection Connection::connect(const Endpoint& to, int timeout_ms, std::string& err) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return err = errno_text("socket"), Connection();
  Connection c(fd);
  const sockaddr_in a = socket_address(to);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (errno != EINPROGRESS) return err = errno_text(("connect to " + to_string(to)).c_str()), Connection();
    pollfd p{fd, POLLOUT, 0};
    int soerr = 0;
    socklen_t len = sizeof soerr;
    if (::poll(&p, 1, timeout_ms) != 1)
      return err = "connect to " + to_string(to) + ": no answer within " + std::to_string(timeout_ms) + " ms",
             Connection();
    if (getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &len) != 0 || soerr != 0)
      return err = "connect to " + to_string(to) + ": " + std::strerror(soerr), Connection();
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // lock-step: no Nagle delay
  return c;
}

bool Connection::send(const std::vector<std::uint8_t>& bytes, std::string& err) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 10'000) != 1) return err = "send: the peer takes nothing for 10 s", false;
    } else {
      return err = errno_text("send"), false;
    }
  }
  return true;
}

Received Connection::read_exact(std::uint8_t* p, std::size_t n, std::int64_t deadline_ms, std::string& err) {
  std::size_t done = 0;
  bool extended = false;  // a message under way gets 5 s more once
  while (done < n) {
    const ssize_t r = ::recv(fd_, p + done, n - done, 0);
    if (r > 0) {
      done += static_cast<std::size_t>(r);
      continue;
    }
    if (r == 0) return err = "the peer closed the connection", Received::Closed;
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return err = errno_text("recv"), Received::Closed;
    const std::int64_t left = deadline_ms - now_ms();
    pollfd q{fd_, POLLIN, 0};
    const int ready = left > 0 ? ::poll(&q, 1, static_cast<int>(left)) : 0;
    if (ready == 0 && done > 0 && !extended) {
      deadline_ms = now_ms() + 5000;
      extended = true;
      continue;
    }
    if (ready == 0) {
      if (done == 0) return err = "nothing received within the deadline", Received::Timeout;
      return err = "a message broke off (" + std::to_string(done) + " of " + std::to_string(n) + " bytes)",
             Received::Malformed;
    }
    if (ready < 0 && errno != EINTR) return err = errno_text("poll"), Received::Closed;
    // A signal with nothing read yet: back to the caller, who may be stopping.
    if (ready < 0 && done == 0) return err = "interrupted", Received::Timeout;
  }
  return Received::Ok;
}

Received Connection::receive(Message& out, int timeout_ms, std::string& err) {
  if (fd_ < 0) return err = "not connected", Received::Closed;
  const std::int64_t deadline = now_ms() + timeout_ms;
  std::uint8_t head[kHeaderBytes];
  Received r = read_exact(head, kHeaderBytes, deadline, err);
  if (r != Received::Ok) return r;
  Header h;
  if (!decode_header(head, h, err)) return Received::Malformed;
  r = read_exact(buffer_.data(), h.length, std::max(deadline, now_ms() + 5000), err);
  if (r == Received::Timeout) return err = "a message broke off after its header", Received::Malformed;
  if (r != Received::Ok) return r;
  return decode_payload(h, buffer_.data(), out, err) ? Received::Ok : Received::Malformed;
}

Listener::~Listener() {
  if (fd_ >= 0) ::close(fd_);
}

bool Listener::open(const Endpoint& at, std::string& err) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return err = errno_text("socket"), false;
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = socket_address(at);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    return err = errno_text(("bind " + to_string(at)).c_str()), false;
  if (::listen(fd_, 1) != 0) return err = errno_text("listen"), false;
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  return true;
}

Connection Listener::accept(int timeout_ms, std::string& err) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready <= 0) {
    if (ready < 0 && errno != EINTR) err = errno_text("poll");
    return Connection();
  }
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return err = errno_text("accept"), Connection();
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return Connection(fd);
}

}  // namespace korevo::hil
