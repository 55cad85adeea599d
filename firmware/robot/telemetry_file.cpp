#include "telemetry_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace korevo::robot {

bool TelemetryFile::open(const std::string& path, std::uint32_t capacity, std::int32_t cpu_hz, Error& err) {
  bytes_ = controller::telemetry_bytes(capacity);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return fail(path, "cannot create the telemetry file", err);
  const int e = posix_fallocate(fd_, 0, static_cast<off_t>(bytes_));
  if (e != 0 && e != EOPNOTSUPP && e != EINVAL) {
    errno = e;
    return fail(path, "cannot allocate the telemetry file (disk full?)", err);
  }
  if (e != 0 && ::ftruncate(fd_, static_cast<off_t>(bytes_)) != 0)
    return fail(path, "cannot size the telemetry file", err);
  region_ = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (region_ == MAP_FAILED) {  // written through instead
    region_ = nullptr;
    memory_.assign(bytes_, 0);
    ring_ = std::make_unique<controller::TelemetryRing>(memory_.data(), capacity, cpu_hz);
    capacity_ = capacity;
    return write_through(0);
  }
  ring_ = std::make_unique<controller::TelemetryRing>(region_, capacity, cpu_hz);
  return true;
}

TelemetryFile::~TelemetryFile() {
  if (region_) {
    ::msync(region_, bytes_, MS_SYNC);
    ::munmap(region_, bytes_);
  }
  if (fd_ >= 0) ::close(fd_);
}

void TelemetryFile::append(const controller::TelemetryRecord& r) {
  ring_->append(r);
  if (!region_) write_through((ring_->written() - 1) % capacity_);
}

bool TelemetryFile::fail(const std::string& path, const char* what, Error& err) {
  return failure(err, {path, 0, 0, std::string(what) + ": " + std::strerror(errno)});
}

bool TelemetryFile::write_through(std::uint64_t slot) {
  const std::size_t at =
      sizeof(controller::TelemetryHeader) + static_cast<std::size_t>(slot) * sizeof(controller::TelemetryRecord);
  return ::pwrite(fd_, memory_.data() + at, sizeof(controller::TelemetryRecord), static_cast<off_t>(at)) >= 0 &&
         ::pwrite(fd_, memory_.data(), sizeof(controller::TelemetryHeader), 0) >= 0;
}

}  // namespace korevo::robot
