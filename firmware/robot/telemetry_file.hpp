#pragma once
// korevo-robot run's telemetry on disk (the format: korevo/controller/telemetry.hpp).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "korevo/controller/telemetry.hpp"
#include "korevo/core/error.hpp"

namespace korevo::robot {

// The telemetry ring in a file mapped shared: the records reach the file
// even if the process dies. The file's blocks are allocated first, so a full
// disk is an error at the start rather than a SIGBUS mid-run. Where a shared
// writable mapping is not allowed (JFFS2 flash), the ring lives in memory
// and each record is written through with pwrite.
class TelemetryFile {
 public:
  // Creates the file of `capacity` records (clock rate `cpu_hz`) and maps it.
  bool open(const std::string& path, std::uint32_t capacity, std::int32_t cpu_hz, Error& err);
  ~TelemetryFile();
  // One record, in the ring and so in the file; allocates nothing.
  void append(const controller::TelemetryRecord& r);

 private:
  static bool fail(const std::string& path, const char* what, Error& err);
  bool write_through(std::uint64_t slot);

  int fd_ = -1;
  void* region_ = nullptr;
  std::size_t bytes_ = 0;
  std::uint32_t capacity_ = 1;
  std::vector<char> memory_;
  std::unique_ptr<controller::TelemetryRing> ring_;
};

}  // namespace korevo::robot
