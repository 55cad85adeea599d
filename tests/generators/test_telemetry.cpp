// korevo-test-telemetry FILE COUNTS_PER_M WHEELBASE_M: writes the telemetry
// of a robot that drove a circle, 300 steps at 30 FPS with omega 1 rad/s
// and V 0.1 m/s, its position registers following exactly (for replay).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "korevo/controller/telemetry.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: korevo-test-telemetry FILE COUNTS_PER_M WHEELBASE_M\n");
    return 2;
  }
  const double counts_per_m = std::atof(argv[2]), b = std::atof(argv[3]);
  const std::uint32_t n = 300;
  std::vector<unsigned char> region(korevo::controller::telemetry_bytes(n));
  korevo::controller::TelemetryRing ring(region.data(), n, 400'000'000);
  const double omega = 1.0, v = 0.1, dt = 1.0 / 30;
  double left = 0, right = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    korevo::controller::TelemetryRecord r{};
    r.sequence = k;
    r.start_us = 1'000'000 + static_cast<std::int64_t>(k) * 33'333;
    r.capture_us = r.start_us - 33'000;
    r.end_us = r.start_us + 9'000;
    r.program_cycles = 2'000'000;
    r.omega_q16 = static_cast<std::int32_t>(omega * 65536);
    r.v_q16 = static_cast<std::int32_t>(v * 65536);
    r.odometry_left = static_cast<std::int32_t>(std::lround(left));
    r.odometry_right = static_cast<std::int32_t>(std::lround(right));
    ring.append(r);
    left += (v - omega * b / 2) * dt * counts_per_m;
    right += (v + omega * b / 2) * dt * counts_per_m;
  }
  FILE* f = std::fopen(argv[1], "wb");
  if (!f || std::fwrite(region.data(), 1, region.size(), f) != region.size() || std::fclose(f) != 0) return 1;
  return 0;
}
