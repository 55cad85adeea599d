// Writes the telemetry fuzz target's seed corpus into the folder given: a
// ring not yet full and one that has wrapped, as the robot writes them.
#include <cstdio>
#include <string>
#include <vector>

#include "korevo/controller/telemetry.hpp"

int main(int argc, char** argv) {
  using namespace korevo::controller;
  if (argc != 2) return 2;
  for (const int written : {3, 11}) {
    std::vector<char> region(telemetry_bytes(8));
    TelemetryRing ring(region.data(), 8, 400'000'000);
    for (int k = 0; k < written; ++k) {
      TelemetryRecord r{};
      r.sequence = static_cast<std::uint32_t>(k);
      r.capture_us = 1000 + 33'333 * k;
      r.start_us = r.capture_us + 500;
      r.end_us = r.start_us + 20'000;
      r.program_cycles = 1'000'000;
      ring.append(r);
    }
    const std::string path = std::string(argv[1]) + "/ring-" + std::to_string(written);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 1;
    std::fwrite(region.data(), 1, region.size(), f);
    std::fclose(f);
  }
  return 0;
}
