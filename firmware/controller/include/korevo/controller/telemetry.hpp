#pragma once
// The robot's telemetry: one fixed-size record a control step, in a ring of
// `capacity` records behind a small header, all in one memory region (on
// the robot, a file mapped shared, so the records reach the file even if the
// loop crashes). Little-endian, as both the XScale and x86-64 are. The
// desktop reads the same layout (docs/robot.md, "Telemetry").
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "korevo/controller/step_status.hpp"
#include "korevo/core/error.hpp"
#include "korevo/core/limits.hpp"

namespace korevo::controller {

// Format 2 added the state registers (80-byte records), format 3 the
// program's last outputs (88 bytes); files of formats 1 (64 bytes) and 2
// still read, what they lack zero.
inline constexpr char kTelemetryMagic[8] = {'K', 'V', 'T', 'L', 'M', '3', 0, 0};
inline constexpr char kTelemetryMagicV2[8] = {'K', 'V', 'T', 'L', 'M', '2', 0, 0};
inline constexpr char kTelemetryMagicV1[8] = {'K', 'V', 'T', 'L', 'M', '1', 0, 0};
inline constexpr std::uint32_t kTelemetryRecordSizeV2 = 80;
inline constexpr std::uint32_t kTelemetryRecordSizeV1 = 64;

struct TelemetryHeader {
  char magic[8];
  std::uint32_t record_size;  // sizeof(TelemetryRecord)
  std::uint32_t capacity;     // records in the ring
  std::uint64_t written;      // records written in all; the newest is (written - 1) % capacity
  std::int32_t cpu_hz;        // of the cost profile the cycles are counted with
  std::uint32_t reserved;
};
static_assert(sizeof(TelemetryHeader) == 32);

struct TelemetryRecord {
  std::uint32_t sequence;  // the frame's
  std::uint8_t status;     // controller::StepStatus
  std::uint8_t reserved[3];
  std::int64_t capture_us;  // the frame's capture time (CLOCK_MONOTONIC)
  std::int64_t start_us;    // the step's start and end
  std::int64_t end_us;
  std::int64_t program_cycles;                         // the evaluation's cycles under the cost profile
  std::int32_t omega_q16, v_q16, left_q16, right_q16;  // the command sent
  std::int32_t odometry_left, odometry_right;          // position registers after the command
  std::int32_t state_q16[4];  // the state primitives' registers after the evaluation (format 2)
  // What LASTOMEGA and LASTV read in the next step: the program's unclamped
  // outputs of its last evaluation that succeeded (format 3).
  std::int32_t last_omega_q16, last_v_q16;
};
static_assert(sizeof(TelemetryRecord) == 88);
static_assert(sizeof(TelemetryRecord::state_q16) / sizeof(std::int32_t) == kStateRegisters);

inline std::size_t telemetry_bytes(std::uint32_t capacity) {
  return sizeof(TelemetryHeader) + std::size_t{capacity} * sizeof(TelemetryRecord);
}

// Writes records into a region of telemetry_bytes(capacity) bytes; no
// allocation, so it can run inside the control loop.
class TelemetryRing {
 public:
  TelemetryRing(void* region, std::uint32_t capacity, std::int32_t cpu_hz)
      : capacity_(capacity ? capacity : 1),
        header_(static_cast<TelemetryHeader*>(region)),
        records_(reinterpret_cast<TelemetryRecord*>(static_cast<char*>(region) + sizeof(TelemetryHeader))) {
    TelemetryHeader h{};
    std::memcpy(h.magic, kTelemetryMagic, sizeof h.magic);
    h.record_size = sizeof(TelemetryRecord);
    h.capacity = capacity_;
    h.cpu_hz = cpu_hz;
    *header_ = h;
  }
  // The ring's own count and capacity, not the file's: another process
  // touching the file cannot make the writer index out of its region.
  void append(const TelemetryRecord& r) {
    records_[written_ % capacity_] = r;
    header_->written = ++written_;  // after the record: a reader never sees a count ahead of its data
  }
  std::uint64_t written() const { return written_; }

 private:
  std::uint32_t capacity_;
  std::uint64_t written_ = 0;
  TelemetryHeader* header_;
  TelemetryRecord* records_;
};

// Reads a telemetry file's bytes: the records in the order they were
// written (the last `capacity` of them). False with `err` for anything that
// is not a complete telemetry file, or that no robot run can have written:
// a clock rate, times or cycles out of range, steps whose times run
// backwards, an unknown status, or a count of records written beyond the
// ring's slots over slots never written (readers subtract and divide them
// without checks).
inline bool read_telemetry(const std::string& bytes, TelemetryHeader& header, std::vector<TelemetryRecord>& out,
                           Error& err) {
  if (bytes.size() < sizeof(TelemetryHeader)) return failure(err, {"", 0, 0, "too short for a telemetry header"});
  std::memcpy(&header, bytes.data(), sizeof header);
  const int format = std::memcmp(header.magic, kTelemetryMagic, sizeof header.magic) == 0     ? 3
                     : std::memcmp(header.magic, kTelemetryMagicV2, sizeof header.magic) == 0 ? 2
                     : std::memcmp(header.magic, kTelemetryMagicV1, sizeof header.magic) == 0 ? 1
                                                                                              : 0;
  if (format == 0) return failure(err, {"", 0, 0, "not a korevo telemetry file"});
  const std::uint32_t record_size = format == 3   ? sizeof(TelemetryRecord)
                                    : format == 2 ? kTelemetryRecordSizeV2
                                                  : kTelemetryRecordSizeV1;
  if (header.record_size != record_size)
    return failure(err, {"", 0, 0,
                         "record size " + std::to_string(header.record_size) + ", expected " +
                             std::to_string(record_size) + " (format " + std::to_string(format) + ")"});
  if (header.capacity == 0)
    return failure(err, {"", 0, 0, "the header's capacity is 0 records: a telemetry ring holds at least one"});
  if (bytes.size() < sizeof(TelemetryHeader) + std::size_t{header.capacity} * record_size)
    return failure(err, {"", 0, 0, "truncated: the header promises " + std::to_string(header.capacity) + " records"});
  if (header.cpu_hz <= 0)
    return failure(err, {"", 0, 0, "clock rate " + std::to_string(header.cpu_hz) + " Hz: not a robot's"});
  const std::uint64_t n = header.written < header.capacity ? header.written : header.capacity;
  out.clear();
  // Microsecond times of a monotonic clock: non-negative, under 2^52 (142
  // years), each step ending after it starts.
  constexpr std::int64_t kMaxUs = std::int64_t{1} << 52;
  const TelemetryRecord never_written{};
  for (std::uint64_t k = header.written - n; k < header.written; ++k) {
    TelemetryRecord r{};
    std::memcpy(&r, bytes.data() + sizeof(TelemetryHeader) + (k % header.capacity) * record_size, record_size);
    const std::string which = "record " + std::to_string(out.size());
    if (r.start_us < 0 || r.start_us > kMaxUs || r.end_us < r.start_us || r.end_us > kMaxUs || r.capture_us < 0 ||
        r.capture_us > kMaxUs || r.program_cycles < 0 || r.program_cycles > kMaxUs)
      return failure(err, {"", 0, 0, which + ": times or cycles no robot run can have written"});
    if (r.status >= kStepStatusCount)
      return failure(err, {"", 0, 0,
                           which + ": unknown status " + std::to_string(r.status) + " (0 to " +
                               std::to_string(kStepStatusCount - 1) + " are a step's)"});
    // A ring that wrapped has every slot written.
    if (header.written > header.capacity && std::memcmp(&r, &never_written, record_size) == 0)
      return failure(err, {"", 0, 0,
                           which + ": never written, though the header counts " + std::to_string(header.written) +
                               " records in " + std::to_string(header.capacity) + " slots"});
    if (!out.empty() && r.start_us < out.back().start_us)
      return failure(err,
                     {"", 0, 0,
                      which + ": starts at " + std::to_string(r.start_us) + " us, before " + "the record before it (" +
                          std::to_string(out.back().start_us) + " us): times that run backwards"});
    out.push_back(r);
  }
  return true;
}

}  // namespace korevo::controller
