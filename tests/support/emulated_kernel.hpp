#pragma once
// Emulated devices at the kernel boundary (hal::Syscalls): a V4L2 camera
// that streams YUV420 frames in emulated time, and an i2c-dev bus with
// KoreMotor controllers (register map, a first-order speed response, error
// flags, NACKs and timeouts). The shipped drivers run against them
// unchanged. Time is emulated: it moves only when the driver sleeps, polls
// or talks to the bus.
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "korevo/hal/syscalls.hpp"

namespace korevo::test {

// A bounded queue that never allocates, so the emulated kernel's own work
// does not count as the driver's in the no-allocation tests.
template <typename T, std::size_t N>
class FixedQueue {
 public:
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  const T& front() const { return items_[head_]; }
  void push_back(const T& v) {
    if (count_ == N) return;  // never more than the driver's buffers
    items_[(head_ + count_++) % N] = v;
  }
  void pop_front() {
    head_ = (head_ + 1) % N;
    --count_;
  }
  void clear() { head_ = count_ = 0; }

 private:
  std::array<T, N> items_{};
  std::size_t head_ = 0, count_ = 0;
};

class EmulatedKernel : public hal::Syscalls {
 public:
  static constexpr int kCameraFd = 3, kBusFd = 4;

  // ---- the camera ----
  struct Camera {
    bool present = true;
    std::uint32_t pixelformat = V4L2_PIX_FMT_YUV420;      // what the device offers
    int width = 160, height = 120, bytes_per_line = 176;  // padded rows
    std::int64_t period_us = 33'333;
    // Injected faults.
    int eintr = 0;                              // the next ioctls interrupted
    int dqbuf_errno = 0;                        // the next DQBUF fails with this (EIO, ENODEV), once
    std::uint32_t error_sequence = 0xFFFFFFFF;  // this frame comes flagged V4L2_BUF_FLAG_ERROR
    bool stalled = false;                       // no more frames
    bool pollerr = false;
    int opens = 0;
    std::vector<std::pair<std::uint32_t, std::int32_t>> controls_set;
    // State.
    bool streaming = false;
    std::int64_t stream_start_us = 0;
    std::uint32_t produced = 0;  // frames the sensor has delivered (dropped ones too)
    std::vector<std::vector<std::uint8_t>> buffers;
    FixedQueue<std::uint32_t, 8> queued;  // buffer indices the driver gave us
    struct Ready {
      std::uint32_t index, sequence, flags;
      std::int64_t t_us;
    };
    FixedQueue<Ready, 8> ready;
  } camera;

  // ---- the I2C bus and its KoreMotors ----
  struct Motor {
    std::array<std::uint8_t, 128> reg{};
    double speed = 0;     // speed units
    double position = 0;  // counts
    double lag_s = 0.05;
    double accel_units_s2 = 0;       // the profile's acceleration limit (0: none)
    double units_per_count_s = 7.2;  // speed units per position count a second
    int writes = 0;
  };
  std::map<int, Motor> motors;  // by 7-bit address
  int nacks = 0;                // the next transfers fail (EREMOTEIO)
  int nack_address = -1;        // ... only those to this address (-1: any)
  bool nack_forever = false;
  std::int64_t transfer_us = 100;  // bus time of a transfer
  std::int64_t now = 1'000'000;

  EmulatedKernel() {
    for (int a : {0x0B, 0x0C}) motors[a].reg[0] = 0x4A;  // firmware version 4, revision 10
  }

  static std::int32_t set_point(const Motor& m) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(m.reg[0x2F + k]) << (8 * k);
    return static_cast<std::int32_t>(v);
  }
  static std::uint16_t reg16(const Motor& m, int r) {
    return static_cast<std::uint16_t>(m.reg[r] | (m.reg[r + 1] << 8));
  }

  // What a failing system call does: sets errno, returns -1.
  static int fail(int error_number) {
    errno = error_number;
    return -1;
  }

  // Syscalls
  int open(const char* path, int) override {
    if (std::string(path) == "/dev/video0") {
      if (!camera.present) return fail(ENOENT);
      ++camera.opens;
      return kCameraFd;
    }
    if (std::string(path) == "/dev/i2c-0") return kBusFd;
    return fail(ENOENT);
  }
  int close(int fd) override {
    if (fd == kCameraFd) {
      camera.streaming = false;
      camera.queued.clear();
      camera.ready.clear();
    }
    return 0;
  }
  int ioctl(int fd, unsigned long request, void* arg) override {
    if (fd == kCameraFd) return camera_ioctl(request, arg);
    if (fd == kBusFd && request == I2C_RDWR) return i2c_rdwr(*static_cast<i2c_rdwr_ioctl_data*>(arg));
    return fail(ENOTTY);
  }
  int poll(struct pollfd* fds, unsigned long, int timeout_ms) override {
    produce();
    if (camera.pollerr) {
      fds[0].revents = POLLERR;
      return 1;
    }
    if (camera.ready.empty()) {
      const std::int64_t until = now + std::int64_t{timeout_ms} * 1000;
      const std::int64_t next = camera.stream_start_us + std::int64_t{camera.produced} * camera.period_us;
      now = camera.streaming && !camera.stalled && next <= until ? next : until;
      produce();
    }
    fds[0].revents = camera.ready.empty() ? 0 : POLLIN;
    return camera.ready.empty() ? 0 : 1;
  }
  void* mmap(std::size_t length, int, int, int fd, off_t offset) override {
    const std::size_t i = static_cast<std::size_t>(offset) / 0x10000;
    if (fd != kCameraFd || i >= camera.buffers.size() || length > camera.buffers[i].size()) return MAP_FAILED;
    return camera.buffers[i].data();
  }
  int munmap(void*, std::size_t) override { return 0; }
  ssize_t read(int, void*, std::size_t) override { return fail(EINVAL); }
  ssize_t write(int, const void*, std::size_t) override { return fail(EINVAL); }
  std::int64_t monotonic_us() override { return now; }
  void sleep_us(std::int64_t us) override {
    if (us > 0) now += us, advance_motors(us);
  }

  // Frames the sensor has delivered by now go into queued buffers; with none
  // queued the frame is lost (the driver sees a gap in the sequence).
  void produce() {
    if (!camera.streaming || camera.stalled) return;
    while (camera.stream_start_us + std::int64_t{camera.produced} * camera.period_us <= now) {
      const std::uint32_t seq = camera.produced++;
      if (camera.queued.empty()) continue;
      const std::uint32_t i = camera.queued.front();
      camera.queued.pop_front();
      std::vector<std::uint8_t>& b = camera.buffers[i];
      // A light floor with a dark line right of the centre (columns 110 to
      // 119); each row's first byte carries the frame's sequence number.
      for (int r = 0; r < camera.height; ++r) {
        std::uint8_t* row = b.data() + static_cast<std::size_t>(r) * camera.bytes_per_line;
        std::memset(row, 200, static_cast<std::size_t>(camera.width));
        std::memset(row + 110, 20, 10);
        row[0] = static_cast<std::uint8_t>(seq & 0xFF);
      }
      camera.ready.push_back(
          {i, seq, V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | (seq == camera.error_sequence ? V4L2_BUF_FLAG_ERROR : 0u),
           camera.stream_start_us + std::int64_t{seq} * camera.period_us});
    }
  }

 private:
  int camera_ioctl(unsigned long request, void* arg) {
    if (camera.eintr > 0) {
      --camera.eintr;
      return fail(EINTR);
    }
    switch (request) {
      case VIDIOC_QUERYCAP: {
        auto* c = static_cast<v4l2_capability*>(arg);
        *c = {};
        std::strcpy(reinterpret_cast<char*>(c->driver), "emulated");
        std::strcpy(reinterpret_cast<char*>(c->card), "emulated YUV420 camera");
        c->capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
        return 0;
      }
      case VIDIOC_S_FMT: {
        auto* f = static_cast<v4l2_format*>(arg);
        f->fmt.pix.pixelformat = camera.pixelformat;
        f->fmt.pix.width = static_cast<std::uint32_t>(camera.width);
        f->fmt.pix.height = static_cast<std::uint32_t>(camera.height);
        f->fmt.pix.bytesperline = static_cast<std::uint32_t>(camera.bytes_per_line);
        f->fmt.pix.sizeimage = static_cast<std::uint32_t>(camera.bytes_per_line * camera.height * 3 / 2);
        return 0;
      }
      case VIDIOC_S_PARM:
        return 0;
      case VIDIOC_S_CTRL: {
        auto* c = static_cast<v4l2_control*>(arg);
        camera.controls_set.push_back({c->id, c->value});
        return 0;
      }
      case VIDIOC_QUERYCTRL: {
        auto* q = static_cast<v4l2_queryctrl*>(arg);
        const std::uint32_t ids[] = {V4L2_CID_BRIGHTNESS, V4L2_CID_GAIN};
        const std::uint32_t after = q->id & ~V4L2_CTRL_FLAG_NEXT_CTRL;
        for (std::uint32_t id : ids)
          if ((q->id & V4L2_CTRL_FLAG_NEXT_CTRL) ? id > after : id == after) {
            *q = {};
            q->id = id;
            std::strcpy(reinterpret_cast<char*>(q->name), id == V4L2_CID_GAIN ? "Gain" : "Brightness");
            q->minimum = 0;
            q->maximum = 255;
            q->default_value = 128;
            return 0;
          }
        return fail(EINVAL);
      }
      case VIDIOC_G_CTRL:
        static_cast<v4l2_control*>(arg)->value = 128;
        return 0;
      case VIDIOC_REQBUFS: {
        auto* r = static_cast<v4l2_requestbuffers*>(arg);
        camera.buffers.assign(r->count, std::vector<std::uint8_t>(
                                            static_cast<std::size_t>(camera.bytes_per_line * camera.height * 3 / 2)));
        return 0;
      }
      case VIDIOC_QUERYBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (b->index >= camera.buffers.size()) return fail(EINVAL);
        b->length = static_cast<std::uint32_t>(camera.buffers[b->index].size());
        b->m.offset = b->index * 0x10000;
        return 0;
      }
      case VIDIOC_QBUF:
        camera.queued.push_back(static_cast<v4l2_buffer*>(arg)->index);
        return 0;
      case VIDIOC_STREAMON:
        camera.streaming = true;
        camera.stream_start_us = now;
        camera.produced = 0;
        return 0;
      case VIDIOC_STREAMOFF:
        camera.streaming = false;
        return 0;
      case VIDIOC_DQBUF: {
        if (camera.dqbuf_errno) {
          const int e = camera.dqbuf_errno;
          camera.dqbuf_errno = 0;
          return fail(e);
        }
        produce();
        if (camera.ready.empty()) return fail(EAGAIN);
        const Camera::Ready r = camera.ready.front();
        camera.ready.pop_front();
        auto* b = static_cast<v4l2_buffer*>(arg);
        b->index = r.index;
        b->sequence = r.sequence;
        b->flags = r.flags;
        b->bytesused = static_cast<std::uint32_t>(camera.buffers[r.index].size());
        b->timestamp.tv_sec = static_cast<decltype(b->timestamp.tv_sec)>(r.t_us / 1'000'000);
        b->timestamp.tv_usec = static_cast<decltype(b->timestamp.tv_usec)>(r.t_us % 1'000'000);
        return 0;
      }
      default:
        return fail(ENOTTY);
    }
  }

  void advance_motors(std::int64_t dt_us) {
    const double dt = static_cast<double>(dt_us) * 1e-6;
    for (auto& [addr, m] : motors) {
      const bool running = m.reg[0x28] == 1 && (m.reg[0x2C] == 3 || m.reg[0x2C] == 4) && m.reg[0x2D] == 0;
      const double target = running ? set_point(m) : 0.0;
      // A first-order lag whose rate of change the profile limits (as the
      // twin's motor model), integrated in steps of at most 1 ms.
      for (double left = dt; left > 1e-12;) {
        const double h = std::min(left, 0.001);
        double change = (target - m.speed) * (1 - std::exp(-h / m.lag_s));
        if (m.accel_units_s2 > 0) change = std::clamp(change, -m.accel_units_s2 * h, m.accel_units_s2 * h);
        m.speed += change;
        m.position += m.speed * h / m.units_per_count_s;
        left -= h;
      }
      const auto p = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(m.position)));
      for (int k = 0; k < 4; ++k) m.reg[0x34 + k] = static_cast<std::uint8_t>(p >> (8 * k));
    }
  }

  int i2c_rdwr(i2c_rdwr_ioctl_data& d) {
    now += transfer_us;
    advance_motors(transfer_us);
    const int addr = d.msgs[0].addr;
    if (nacks > 0 && (nack_address < 0 || nack_address == addr)) {
      if (!nack_forever) --nacks;
      return fail(EREMOTEIO);
    }
    auto it = motors.find(addr);
    if (it == motors.end()) return fail(ENXIO);
    Motor& m = it->second;
    const i2c_msg& w = d.msgs[0];
    if (w.len < 1) return fail(EINVAL);
    const int reg = w.buf[0];
    for (int k = 1; k < w.len; ++k) m.reg[(reg + k - 1) & 127] = w.buf[k];
    if (w.len > 1) ++m.writes;
    if (d.nmsgs == 2)
      for (int k = 0; k < d.msgs[1].len; ++k) d.msgs[1].buf[k] = m.reg[(reg + k) & 127];
    return static_cast<int>(d.nmsgs);
  }
};

}  // namespace korevo::test
