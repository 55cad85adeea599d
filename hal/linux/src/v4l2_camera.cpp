#include "korevo/hal/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace korevo::hal {

V4l2Camera::V4l2Camera(Syscalls& sys, const V4l2Settings& settings) : sys_(sys), settings_(settings) {
  settings_.buffers = std::clamp(settings_.buffers, 2, 4);
}

V4l2Camera::~V4l2Camera() { close(); }

int V4l2Camera::xioctl(unsigned long request, void* arg) {
  for (;;) {
    const int r = sys_.ioctl(fd_, request, arg);
    if (r >= 0 || errno != EINTR) return r;
    ++stats_.interrupted;
  }
}

bool V4l2Camera::fail(const std::string& what) {
  error_ = Error{settings_.device, 0, 0, what};
  close();
  return false;
}

bool V4l2Camera::set_control(std::uint32_t id, std::int32_t value, const char* name) {
  v4l2_control c{};
  c.id = id;
  c.value = value;
  if (xioctl(VIDIOC_S_CTRL, &c) < 0) {
    error_ = Error{settings_.device, 0, 0, std::string("cannot set ") + name + " (" + std::strerror(errno) + ")"};
    return false;
  }
  return true;
}

bool V4l2Camera::open() {
  close();
  fd_ = sys_.open(settings_.device.c_str(), O_RDWR | O_NONBLOCK);
  if (fd_ < 0) return fail(std::string("cannot open: ") + std::strerror(errno));
  v4l2_capability cap{};
  if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) return fail("not a V4L2 device (VIDIOC_QUERYCAP failed)");
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING))
    return fail("the device cannot capture video by streaming");
  driver_ =
      std::string(reinterpret_cast<const char*>(cap.driver)) + " (" + reinterpret_cast<const char*>(cap.card) + ")";

  // Format first, then the frame rate.
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(settings_.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(settings_.height);
  fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_YUV420;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(VIDIOC_S_FMT, &fmt) < 0) return fail(std::string("VIDIOC_S_FMT failed: ") + std::strerror(errno));
  if (fmt.fmt.pix.pixelformat != V4L2_PIX_FMT_YUV420)
    return fail("the camera does not offer YUV420 (YU12); build the libv4l2 back-end (KOREVO_LIBV4L2) to convert");
  if (static_cast<int>(fmt.fmt.pix.width) != settings_.width ||
      static_cast<int>(fmt.fmt.pix.height) != settings_.height)
    return fail("the driver gave " + std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height) +
                " instead of " + std::to_string(settings_.width) + "x" + std::to_string(settings_.height));
  width_ = settings_.width;
  height_ = settings_.height;
  bytes_per_line_ = fmt.fmt.pix.bytesperline ? static_cast<int>(fmt.fmt.pix.bytesperline) : width_;
  const std::uint32_t needed = static_cast<std::uint32_t>(bytes_per_line_ * height_ * 3 / 2);
  image_size_ = std::max(fmt.fmt.pix.sizeimage, needed);
  if (bytes_per_line_ < width_) return fail("the driver's bytesperline is narrower than the image");

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(settings_.fps);
  interval_s_ = 1.0 / settings_.fps;
  if (xioctl(VIDIOC_S_PARM, &parm) == 0 && parm.parm.capture.timeperframe.denominator > 0)
    interval_s_ = static_cast<double>(parm.parm.capture.timeperframe.numerator) /
                  parm.parm.capture.timeperframe.denominator;  // the driver may adjust it

  // Fixed controls: an evolved THRESH depends on absolute gray levels.
  const bool controls_set =
      (settings_.exposure < 0 || (set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, "manual exposure") &&
                                  set_control(V4L2_CID_EXPOSURE_ABSOLUTE, settings_.exposure, "exposure"))) &&
      (settings_.gain < 0 ||
       (set_control(V4L2_CID_AUTOGAIN, 0, "manual gain") && set_control(V4L2_CID_GAIN, settings_.gain, "gain"))) &&
      (settings_.white_balance < 0 ||
       (set_control(V4L2_CID_AUTO_WHITE_BALANCE, 0, "manual white balance") &&
        set_control(V4L2_CID_WHITE_BALANCE_TEMPERATURE, settings_.white_balance, "white balance")));
  if (!controls_set) {  // set_control said which
    close();
    return false;
  }

  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(settings_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_REQBUFS, &req) < 0 || req.count < 2)
    return fail("cannot get 2 or more mmap buffers (VIDIOC_REQBUFS)");
  buffers_.assign(std::min<std::uint32_t>(req.count, 4), Buffer{});
  for (std::uint32_t i = 0; i < buffers_.size(); ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(VIDIOC_QUERYBUF, &b) < 0) return fail("VIDIOC_QUERYBUF failed");
    void* p = sys_.mmap(b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail(std::string("mmap failed: ") + std::strerror(errno));
    buffers_[i] = Buffer{p, b.length};
    if (b.length < needed) return fail("a buffer is smaller than a YUV420 frame");
  }
  for (std::uint32_t i = 0; i < buffers_.size(); ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(VIDIOC_QBUF, &b) < 0) return fail("VIDIOC_QBUF failed");
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMON, &type) < 0) return fail(std::string("VIDIOC_STREAMON failed: ") + std::strerror(errno));
  held_ = -1;
  last_sequence_ = -1;
  backoff_us_ = 0;
  error_ = Error{};
  return true;
}

void V4l2Camera::close() {
  if (fd_ < 0) return;
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  sys_.ioctl(fd_, VIDIOC_STREAMOFF, &type);
  for (Buffer& b : buffers_)
    if (b.data) sys_.munmap(b.data, b.length);
  buffers_.clear();
  sys_.close(fd_);
  fd_ = -1;
  held_ = -1;
}

void V4l2Camera::device_lost(const char* why) {
  error_ = Error{settings_.device, 0, 0, std::string(why) + " (" + std::strerror(errno) + "): closed, reopening"};
  close();
  backoff_us_ = backoff_us_ == 0 ? settings_.reopen_backoff_us : std::min<std::int64_t>(2 * backoff_us_, 2'000'000);
  reopen_at_us_ = sys_.monotonic_us() + backoff_us_;
}

CameraStatus V4l2Camera::next_frame(std::int64_t deadline_us, Frame& out) {
  if (fd_ < 0) {  // lost: reopen after the back-off, never past the deadline
    const std::int64_t now = sys_.monotonic_us();
    if (now < reopen_at_us_) sys_.sleep_us(std::min(reopen_at_us_, deadline_us) - now);
    if (sys_.monotonic_us() < reopen_at_us_) return CameraStatus::Fault;
    const std::int64_t backoff = backoff_us_;
    if (!open()) {
      backoff_us_ = std::min<std::int64_t>(2 * std::max<std::int64_t>(backoff, settings_.reopen_backoff_us), 2'000'000);
      reopen_at_us_ = sys_.monotonic_us() + backoff_us_;
      return CameraStatus::Fault;
    }
    ++stats_.reopens;
  }
  if (held_ >= 0) {  // the caller is done with the last frame
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(held_);
    held_ = -1;
    if (xioctl(VIDIOC_QBUF, &b) < 0) {
      device_lost("VIDIOC_QBUF failed");
      return CameraStatus::Fault;
    }
  }
  for (;;) {
    // Drain: keep the newest good frame, give the others back.
    v4l2_buffer newest{};
    bool have = false;
    for (;;) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      if (xioctl(VIDIOC_DQBUF, &b) < 0) {
        if (errno == EAGAIN) break;
        device_lost("VIDIOC_DQBUF failed");
        return CameraStatus::Fault;
      }
      if (b.index >= buffers_.size()) {
        errno = EIO;
        device_lost("the driver returned an unknown buffer");
        return CameraStatus::Fault;
      }
      const bool bad = (b.flags & V4L2_BUF_FLAG_ERROR) != 0;
      if (bad) ++stats_.error_buffers;
      if (bad || have) {
        v4l2_buffer& back = bad ? b : newest;
        if (xioctl(VIDIOC_QBUF, &back) < 0) {
          device_lost("VIDIOC_QBUF failed");
          return CameraStatus::Fault;
        }
      }
      if (!bad) {
        newest = b;
        have = true;
      }
    }
    if (have) {
      if (last_sequence_ >= 0 && newest.sequence > last_sequence_ + 1)
        stats_.dropped += static_cast<std::uint32_t>(newest.sequence - last_sequence_ - 1);
      last_sequence_ = newest.sequence;
      ++stats_.frames;
      held_ = static_cast<int>(newest.index);
      const Buffer& buf = buffers_[newest.index];
      out.data = static_cast<const std::uint8_t*>(buf.data);
      out.size = std::min<std::size_t>(newest.bytesused ? newest.bytesused : image_size_, buf.length);
      out.width = width_;
      out.height = height_;
      out.bytes_per_line = bytes_per_line_;
      // The driver's capture time when it is on CLOCK_MONOTONIC; older
      // drivers stamp wall-clock time, so the dequeue time stands in.
      out.capture_us = (newest.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC
                           ? static_cast<std::int64_t>(newest.timestamp.tv_sec) * 1'000'000 + newest.timestamp.tv_usec
                           : sys_.monotonic_us();
      out.sequence = newest.sequence;
      return CameraStatus::Ok;
    }
    const std::int64_t now = sys_.monotonic_us();
    if (now >= deadline_us) return CameraStatus::Timeout;
    pollfd p{fd_, POLLIN, 0};
    const int timeout_ms = static_cast<int>(std::min<std::int64_t>((deadline_us - now + 999) / 1000, 60'000));
    const int r = sys_.poll(&p, 1, timeout_ms);
    if (r < 0) {
      if (errno == EINTR) {
        ++stats_.interrupted;
        continue;
      }
      device_lost("poll failed");
      return CameraStatus::Fault;
    }
    if (r == 0) return CameraStatus::Timeout;
    if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
      errno = EIO;
      device_lost("poll reported an error");
      return CameraStatus::Fault;
    }
  }
}

std::vector<CameraControl> V4l2Camera::controls() {
  std::vector<CameraControl> out;
  if (fd_ < 0) return out;
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (xioctl(VIDIOC_QUERYCTRL, &q) == 0) {
    if (!(q.flags & V4L2_CTRL_FLAG_DISABLED)) {
      v4l2_control c{};
      c.id = q.id;
      const std::int32_t value = xioctl(VIDIOC_G_CTRL, &c) == 0 ? c.value : q.default_value;
      out.push_back(CameraControl{q.id, reinterpret_cast<const char*>(q.name), q.minimum, q.maximum, value});
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
    if (out.size() > 256) break;  // a driver that never ends the list
  }
  return out;
}

}  // namespace korevo::hal
