#pragma once
// The kernel boundary the Linux drivers talk through: the system calls they
// make, and nothing else. The robot uses the real ones (LinuxSyscalls); the
// tests put emulated devices behind this seam (a V4L2 camera, an i2c-dev bus
// with KoreMotors), so the drivers under test are the shipped drivers.
#include <sys/types.h>

#include <cstddef>
#include <cstdint>

struct pollfd;

namespace korevo::hal {

class Syscalls {
 public:
  virtual ~Syscalls() = default;
  // Each returns what the system call returns and sets errno the same way.
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual int poll(struct pollfd* fds, unsigned long n, int timeout_ms) = 0;
  virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) = 0;
  virtual int munmap(void* addr, std::size_t length) = 0;
  virtual ssize_t read(int fd, void* buf, std::size_t n) = 0;
  virtual ssize_t write(int fd, const void* buf, std::size_t n) = 0;
  // CLOCK_MONOTONIC in microseconds, and a sleep (the drivers' back-off).
  virtual std::int64_t monotonic_us() = 0;
  virtual void sleep_us(std::int64_t us) = 0;
};

// The real system calls.
Syscalls& linux_syscalls();
// The camera's calls through libv4l2 (user-space format conversion), or
// nullptr when this build has no libv4l2 (KOREVO_LIBV4L2 off).
Syscalls* libv4l2_syscalls();

}  // namespace korevo::hal
