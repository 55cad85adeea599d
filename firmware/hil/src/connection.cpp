#include "korevo/hil/connection.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <net/if.h>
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

bool parse_endpoint(std::string_view text, Endpoint& out, Error& err) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) {
    err = Error{"", 0, 0, "'" + std::string(text) + "': expected ADDRESS:PORT"};
    return false;
  }
  const std::string host(text.substr(0, colon)), port(text.substr(colon + 1));
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) {
    err = Error{"", 0, 0, "'" + host + "' is not a numeric IPv4 address (such as 192.168.1.20)"};
    return false;
  }
  // Decimal digits only: no sign, space or base prefix (strtol would take them).
  long p = 0;
  bool digits = !port.empty() && port.size() <= 5;
  for (const char c : port) digits = digits && c >= '0' && c <= '9', p = p * 10 + (c - '0');
  if (!digits || p > 65535) {
    err = Error{"", 0, 0, "'" + port + "' is not a port (decimal digits, 0 to 65535)"};
    return false;
  }
  out.address = ntohl(a.s_addr);
  out.port = static_cast<std::uint16_t>(p);
  return true;
}

bool is_listenable(std::uint32_t address, Error& err) {
  const Endpoint e{address, 0};
  const std::string name = to_string(e).substr(0, to_string(e).rfind(':'));
  if (address == 0) {
    err = Error{"", 0, 0, "0.0.0.0 would listen on every interface; name this robot's address on the lab network"};
    return false;
  }
  if (address == 0xffffffffu) {
    err = Error{"", 0, 0, name + " is the broadcast address"};
    return false;
  }
  if ((address >> 28) == 0xe) {
    err = Error{"", 0, 0, name + " is a multicast address"};
    return false;
  }
  if ((address >> 28) == 0xf) {
    err = Error{"", 0, 0, name + " is a reserved address"};
    return false;
  }
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    bool broadcast = false;
    for (const ifaddrs* i = list; i; i = i->ifa_next)
      if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET && (i->ifa_flags & IFF_BROADCAST) && i->ifa_broadaddr &&
          ntohl(reinterpret_cast<const sockaddr_in*>(i->ifa_broadaddr)->sin_addr.s_addr) == address)
        broadcast = true;
    freeifaddrs(list);
    if (broadcast) {
      err = Error{"", 0, 0, name + " is the broadcast address of one of this machine's networks"};
      return false;
    }
  }
  return true;
}

std::string to_string(const Endpoint& e) {
  in_addr a{};
  a.s_addr = htonl(e.address);
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(e.port);
}

Connection::Connection(int fd) : fd_(fd) { buffer_.resize(kHeaderBytes + kMaxPayloadBytes + kTagBytes); }
Connection::~Connection() { close(); }
Connection::Connection(Connection&& o) noexcept
    : fd_(o.fd_),
      buffer_(std::move(o.buffer_)),
      have_(o.have_),
      need_(o.need_),
      header_(o.header_),
      auth_(std::move(o.auth_)) {
  o.fd_ = -1;
}
Connection& Connection::operator=(Connection&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_, o.fd_ = -1;
    buffer_ = std::move(o.buffer_);
    have_ = o.have_, need_ = o.need_, header_ = o.header_;
    auth_ = std::move(o.auth_);
  }
  return *this;
}

void Connection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Connection Connection::connect(const Endpoint& to, int timeout_ms, Error& err) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    err = Error{"", 0, 0, errno_text("socket")};
    return Connection();
  }
  Connection c(fd);
  const sockaddr_in a = socket_address(to);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (errno != EINPROGRESS) {
      err = Error{"", 0, 0, errno_text(("connect to " + to_string(to)).c_str())};
      return Connection();
    }
    pollfd p{fd, POLLOUT, 0};
    int soerr = 0;
    socklen_t len = sizeof soerr;
    if (::poll(&p, 1, timeout_ms) != 1) {
      err = Error{"", 0, 0, "connect to " + to_string(to) + ": no answer within " + std::to_string(timeout_ms) + " ms"};
      return Connection();
    }
    if (getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &len) != 0 || soerr != 0) {
      err = Error{"", 0, 0, "connect to " + to_string(to) + ": " + std::strerror(soerr)};
      return Connection();
    }
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // lock-step: no Nagle delay
  return c;
}

bool Connection::send(const std::vector<std::uint8_t>& message, Error& err) {
  std::vector<std::uint8_t> tagged;
  const std::vector<std::uint8_t>* out = &message;
  if (auth_ && auth_->can_send() && message.size() >= kHeaderBytes) {
    tagged = message;
    tagged[7] |= kFlagTagged;
    tagged.resize(message.size() + kTagBytes);
    auth_->tag(tagged.data(), tagged.data() + kHeaderBytes, message.size() - kHeaderBytes,
               tagged.data() + message.size());
    out = &tagged;
  }
  const std::vector<std::uint8_t>& bytes = *out;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 10'000) != 1) {
        err = Error{"", 0, 0, "send: the peer takes nothing for 10 s"};
        return false;
      }
    } else {
      {
        err = Error{"", 0, 0, errno_text("send")};
        return false;
      }
    }
  }
  return true;
}

Received Connection::receive_available(Message& out, Error& err) {
  if (fd_ < 0) {
    err = Error{"", 0, 0, "not connected"};
    return Received::Closed;
  }
  for (;;) {
    while (have_ < need_) {
      const ssize_t r = ::recv(fd_, buffer_.data() + have_, need_ - have_, 0);
      if (r > 0) {
        have_ += static_cast<std::size_t>(r);
        continue;
      }
      if (r == 0) {
        err = Error{"", 0, 0, "the peer closed the connection"};
        return Received::Closed;
      }
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        err = Error{"", 0, 0, "nothing whole yet"};
        return Received::Timeout;
      }
      err = Error{"", 0, 0, errno_text("recv")};
      return Received::Closed;
    }
    if (need_ == kHeaderBytes) {  // the header is whole: now the size of the rest is known
      if (!decode_header(buffer_.data(), header_, err)) {
        have_ = 0;
        return Received::Malformed;
      }
      need_ = kHeaderBytes + header_.length + (header_.tagged ? kTagBytes : 0);
      if (need_ > kHeaderBytes) continue;
    }
    const Received r = decode(out, err);
    have_ = 0, need_ = kHeaderBytes;
    return r;
  }
}

Received Connection::receive(Message& out, int timeout_ms, Error& err) {
  std::int64_t deadline = now_ms() + timeout_ms;
  bool extended = false;  // a message under way gets 5 s more once
  for (;;) {
    const Received r = receive_available(out, err);
    if (r != Received::Timeout) return r;
    std::int64_t left = deadline - now_ms();
    if (left <= 0 && have_ > 0 && !extended) {
      deadline = now_ms() + 5000;
      extended = true;
      left = 5000;
    }
    if (left <= 0) {
      if (have_ == 0) {
        err = Error{"", 0, 0, "nothing received within the deadline"};
        return Received::Timeout;
      }
      err =
          Error{"", 0, 0, "a message broke off (" + std::to_string(have_) + " of " + std::to_string(need_) + " bytes)"};
      have_ = 0, need_ = kHeaderBytes;
      return Received::Malformed;
    }
    pollfd q{fd_, POLLIN, 0};
    const int ready = ::poll(&q, 1, static_cast<int>(left));
    if (ready < 0 && errno != EINTR) {
      err = Error{"", 0, 0, errno_text("poll")};
      return Received::Closed;
    }
    // A signal with nothing read yet: back to the caller, who may be stopping.
    if (ready < 0 && have_ == 0) {
      err = Error{"", 0, 0, "interrupted"};
      return Received::Timeout;
    }
  }
}

Received Connection::decode(Message& out, Error& err) {
  const Header& h = header_;
  const std::uint8_t* head = buffer_.data();
  const std::uint8_t* payload = head + kHeaderBytes;
  const std::uint8_t* tag = payload + h.length;
  if (h.tagged && !auth_) {
    err = Error{"", 0, 0, "the peer authenticates its messages (it was given --key): give this side the same key"};
    return Received::Malformed;
  }
  if (auth_ && !h.tagged && h.type != Type::Error) {
    err = Error{"", 0, 0,
                std::string("an unauthenticated ") + type_name(h.type) +
                    ": this side requires the shared key (--key), and the peer sent none"};
    return Received::Malformed;
  }
  if (auth_ && h.tagged && !auth_->verify(head, payload, h.length, tag)) {
    err = Error{"", 0, 0,
                std::string("a ") + type_name(h.type) +
                    " whose tag does not verify (another key, or altered, replayed or reordered on the way)"};
    return Received::Malformed;
  }
  out.authenticated = auth_ && h.tagged;
  return decode_payload(h, payload, out, err) ? Received::Ok : Received::Malformed;
}

Listener::~Listener() {
  if (fd_ >= 0) ::close(fd_);
}

bool Listener::open(const Endpoint& at, Error& err) {
  if (!is_listenable(at.address, err)) return false;
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    err = Error{"", 0, 0, errno_text("socket")};
    return false;
  }
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = socket_address(at);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    err = Error{"", 0, 0, errno_text(("bind " + to_string(at)).c_str())};
    return false;
  }
  // Room for a burst of connections while the doorman is between accepts.
  if (::listen(fd_, 64) != 0) {
    err = Error{"", 0, 0, errno_text("listen")};
    return false;
  }
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  return true;
}

Connection Listener::accept(int timeout_ms, Error& err) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready <= 0) {
    if (ready < 0 && errno != EINTR) err = Error{"", 0, 0, errno_text("poll")};
    return Connection();
  }
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) {
    err = Error{"", 0, 0, errno_text("accept")};
    return Connection();
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return Connection(fd);
}

}  // namespace korevo::hil
