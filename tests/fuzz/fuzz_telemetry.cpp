// libFuzzer target: telemetry files (korevo telemetry, korevo replay), on any
// bytes. read_telemetry must refuse or accept without reading past its
// input, say why it refuses, and accept only records whose times the readers
// can subtract without overflow: at most `capacity` records, each ending
// after it starts, all on one 2^52 us scale.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "korevo/controller/telemetry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace korevo::controller;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  TelemetryHeader h;
  std::vector<TelemetryRecord> records;
  korevo::Error err;
  if (!read_telemetry(bytes, h, records, err)) {
    if (err.message.empty()) std::abort();
    return 0;
  }
  if (h.cpu_hz <= 0 || records.size() > h.capacity) std::abort();
  for (const TelemetryRecord& r : records) {
    const std::int64_t step = r.end_us - r.start_us, span = r.end_us - records.front().start_us;
    if (step < 0 || r.program_cycles < 0) std::abort();
    (void)span;  // UBSan checks the subtraction itself
  }
  return 0;
}
