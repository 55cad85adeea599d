// The libv4l2 back-end: the same V4L2 driver, with libv4l2 in place of the
// raw system calls for the camera, so that cameras without native YUV420
// are converted in user space (at the cost of CPU and a copy). libv4l2 makes
// its own raw system calls beneath this seam, so the emulated devices of the
// tests cannot stand in for it: it is built here but not exercised.
#include <libv4l2.h>

#include "korevo/hal/syscalls.hpp"

namespace korevo::hal {
namespace {

class Libv4l2Syscalls final : public Syscalls {
 public:
  int open(const char* path, int flags) override { return v4l2_open(path, flags); }
  int close(int fd) override { return v4l2_close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override { return v4l2_ioctl(fd, request, arg); }
  int poll(struct pollfd* fds, unsigned long n, int timeout_ms) override {
    return linux_syscalls().poll(fds, n, timeout_ms);
  }
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) override {
    return v4l2_mmap(nullptr, length, prot, flags, fd, offset);
  }
  int munmap(void* addr, std::size_t length) override { return v4l2_munmap(addr, length); }
  ssize_t read(int fd, void* buf, std::size_t n) override { return v4l2_read(fd, buf, n); }
  ssize_t write(int fd, const void* buf, std::size_t n) override { return v4l2_write(fd, buf, n); }
  std::int64_t monotonic_us() override { return linux_syscalls().monotonic_us(); }
  void sleep_us(std::int64_t us) override { linux_syscalls().sleep_us(us); }
};

}  // namespace

Syscalls* libv4l2_syscalls() {
  static Libv4l2Syscalls s;
  return &s;
}

}  // namespace korevo::hal
