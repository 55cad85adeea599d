#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>

#include "korevo/hal/syscalls.hpp"

namespace korevo::hal {
namespace {

class LinuxSyscalls final : public Syscalls {
 public:
  int open(const char* path, int flags) override { return ::open(path, flags | O_CLOEXEC); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override { return ::ioctl(fd, request, arg); }
  int poll(struct pollfd* fds, unsigned long n, int timeout_ms) override {
    return ::poll(fds, static_cast<nfds_t>(n), timeout_ms);
  }
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) override {
    return ::mmap(nullptr, length, prot, flags, fd, offset);
  }
  int munmap(void* addr, std::size_t length) override { return ::munmap(addr, length); }
  ssize_t read(int fd, void* buf, std::size_t n) override { return ::read(fd, buf, n); }
  ssize_t write(int fd, const void* buf, std::size_t n) override { return ::write(fd, buf, n); }
  std::int64_t monotonic_us() override {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
  }
  void sleep_us(std::int64_t us) override {
    if (us <= 0) return;
    timespec ts{static_cast<time_t>(us / 1'000'000), static_cast<long>(us % 1'000'000) * 1000};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
  }
};

}  // namespace

Syscalls& linux_syscalls() {
  static LinuxSyscalls s;
  return s;
}

#if !KOREVO_HAS_LIBV4L2
Syscalls* libv4l2_syscalls() { return nullptr; }
#endif

}  // namespace korevo::hal
