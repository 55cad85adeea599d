#include "korevo/calibration/samples.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace korevo::calibration {
namespace {

constexpr std::string_view kTimingFormat = "korevo-timing-samples 1";
constexpr std::string_view kMotorFormat = "korevo-motor-samples 1";

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t k = s.find(sep);
    out.push_back(s.substr(0, k));
    if (k == std::string_view::npos) return out;
    s.remove_prefix(k + 1);
  }
}

bool to_int(std::string_view s, std::int64_t lo, std::int64_t hi, std::int64_t& out) {
  const std::string t(s);
  if (t.empty() || t.size() > 20) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (*end || errno || v < lo || v > hi) return false;
  out = v;
  return true;
}

bool to_double(std::string_view s, double& out) {
  const std::string t(s);
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return !t.empty() && !*end && out == out && out > -1e300 && out < 1e300;
}

// Lines without their ends; the first must be the format line.
struct Lines {
  std::string_view text;
  int number = 0;
  bool next(std::string_view& line) {
    while (!text.empty()) {
      const std::size_t k = text.find('\n');
      line = text.substr(0, k);
      text = k == std::string_view::npos ? std::string_view{} : text.substr(k + 1);
      ++number;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (number > 1 && (line.empty() || line[0] == '#')) continue;
      return true;
    }
    return false;
  }
};

bool fail(Error& err, int line, const std::string& what) {
  err = Error{"", line, 0, what};
  return false;
}

int entry_by_name(std::string_view name) {
  char buf[24];
  for (int e = 0; e < kCostEntryCount; ++e) {
    cost_entry_name(e, buf);
    if (name == buf) return e;
  }
  return -1;
}

constexpr std::int64_t kMaxCount = std::int64_t{1} << 40;

std::string format_counts(const SampleCounts& c) {
  std::string s;
  auto add = [&](const char* name, std::int64_t calls, std::int64_t pixels) {
    if (calls == 0) return;
    s += (s.empty() ? "" : ",") + std::string(name) + ":" + std::to_string(calls) + ":" + std::to_string(pixels);
  };
  char name[24];
  for (int e = 0; e < kCostEntryCount; ++e) {
    cost_entry_name(e, name);
    add(name, c.ops.calls[e], c.ops.pixels[e]);
  }
  add("readout", c.readout_calls, c.readout_pixels);
  add("loop", c.loop_calls, 0);
  return s.empty() ? "-" : s;
}

bool parse_counts(std::string_view s, SampleCounts& c, std::string& what) {
  c = SampleCounts{};
  if (s == "-") return true;
  for (std::string_view item : split(s, ',')) {
    const std::vector<std::string_view> f = split(item, ':');
    std::int64_t calls = 0, pixels = 0;
    if (f.size() != 3 || !to_int(f[1], 1, kMaxCount, calls) || !to_int(f[2], 0, kMaxCount, pixels)) {
      what = "count '" + std::string(item) + "': expected NAME:CALLS:PIXELS";
      return false;
    }
    if (f[0] == "readout") {
      c.readout_calls = calls, c.readout_pixels = pixels;
    } else if (f[0] == "loop") {
      c.loop_calls = calls;
    } else {
      const int e = entry_by_name(f[0]);
      if (e < 0) {
        what = "count '" + std::string(item) + "': no cost entry '" + std::string(f[0]) + "'";
        return false;
      }
      c.ops.calls[e] = calls, c.ops.pixels[e] = pixels;
    }
  }
  return true;
}

bool parse_meta(std::string_view line, std::vector<std::pair<std::string, std::string>>& meta) {
  const std::vector<std::string_view> f = split(line, '\t');
  if (f.size() != 3 || f[1].empty()) return false;
  meta.emplace_back(std::string(f[1]), std::string(f[2]));
  return true;
}

void format_meta(std::string& out, const std::vector<std::pair<std::string, std::string>>& meta) {
  for (const auto& [k, v] : meta) {
    std::string value = v;
    for (char& ch : value)
      if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
    out += "meta\t" + k + "\t" + value + "\n";
  }
}

}  // namespace

const char* kind_name(SampleKind k) {
  switch (k) {
    case SampleKind::Program:
      return "program";
    case SampleKind::Readout:
      return "readout";
    case SampleKind::Loop:
      return "loop";
    case SampleKind::Motor:
      return "motor";
  }
  return "?";
}

std::string format_timing_samples(const TimingSamples& s) {
  std::string out = std::string(kTimingFormat) + "\n";
  out += "# sample KIND WIDTH HEIGHT REPS TOTAL_NS COUNTS LABEL (tab-separated; docs/calibration.md)\n";
  out += "cpu_hz\t" + std::to_string(s.cpu_hz) + "\n";
  out += "clock_resolution_ns\t" + std::to_string(s.clock_resolution_ns) + "\n";
  format_meta(out, s.meta);
  for (const TimingSample& x : s.samples)
    out += std::string("sample\t") + kind_name(x.kind) + "\t" + std::to_string(x.width) + "\t" +
           std::to_string(x.height) + "\t" + std::to_string(x.reps) + "\t" + std::to_string(x.total_ns) + "\t" +
           format_counts(x.counts) + "\t" + x.label + "\n";
  return out;
}

bool parse_timing_samples(std::string_view text, TimingSamples& out, Error& err) {
  out = TimingSamples{};
  Lines lines{text};
  std::string_view line;
  if (!lines.next(line) || line != kTimingFormat)
    return fail(err, 1, "not a timing-samples file (expected the line '" + std::string(kTimingFormat) + "')");
  bool have_hz = false, have_res = false;
  while (lines.next(line)) {
    const int n = lines.number;
    const std::vector<std::string_view> f = split(line, '\t');
    std::int64_t v = 0;
    if (f[0] == "cpu_hz") {
      if (f.size() != 2 || !to_int(f[1], 1'000'000, 2'000'000'000, v))
        return fail(err, n, "cpu_hz: expected 1e6 to 2e9");
      out.cpu_hz = static_cast<std::int32_t>(v), have_hz = true;
    } else if (f[0] == "clock_resolution_ns") {
      if (f.size() != 2 || !to_int(f[1], 0, 1'000'000'000, v))
        return fail(err, n, "clock_resolution_ns: expected 0 to 1e9");
      out.clock_resolution_ns = v, have_res = true;
    } else if (f[0] == "meta") {
      if (!parse_meta(line, out.meta)) return fail(err, n, "meta: expected 'meta<TAB>KEY<TAB>VALUE'");
    } else if (f[0] == "sample") {
      if (f.size() != 8)
        return fail(err, n, "sample: expected 8 tab-separated fields, found " + std::to_string(f.size()));
      TimingSample s;
      if (f[1] == "program")
        s.kind = SampleKind::Program;
      else if (f[1] == "readout")
        s.kind = SampleKind::Readout;
      else if (f[1] == "loop")
        s.kind = SampleKind::Loop;
      else if (f[1] == "motor")
        s.kind = SampleKind::Motor;
      else
        return fail(err, n, "sample: unknown kind '" + std::string(f[1]) + "'");
      std::int64_t w = 0, h = 0;
      if (!to_int(f[2], 0, 4096, w) || !to_int(f[3], 0, 4096, h)) return fail(err, n, "sample: bad image size");
      s.width = static_cast<int>(w), s.height = static_cast<int>(h);
      if (!to_int(f[4], 1, kMaxCount, s.reps)) return fail(err, n, "sample: REPS must be a positive integer");
      if (!to_int(f[5], 0, kMaxCount * 1000, s.total_ns))
        return fail(err, n, "sample: TOTAL_NS must be a non-negative integer");
      std::string what;
      if (!parse_counts(f[6], s.counts, what)) return fail(err, n, "sample: " + what);
      s.label = std::string(f[7]);
      out.samples.push_back(std::move(s));
    } else {
      return fail(err, n, "unknown line '" + std::string(f[0]) + "'");
    }
  }
  if (!have_hz || !have_res) return fail(err, lines.number, "missing cpu_hz or clock_resolution_ns");
  return true;
}

std::string format_motor_samples(const MotorSamples& s) {
  char buf[128];
  std::string out = std::string(kMotorFormat) + "\n";
  out += "# step T_US LEFT_Q16 RIGHT_Q16 LEFT_COUNTS RIGHT_COUNTS (tab-separated; docs/calibration.md)\n";
  std::snprintf(buf, sizeof buf, "units_per_mps\t%.17g\ncounts_per_m\t%.17g\n", s.units_per_mps, s.counts_per_m);
  out += buf;
  format_meta(out, s.meta);
  for (const MotorSample& x : s.samples) {
    std::snprintf(buf, sizeof buf, "step\t%lld\t%d\t%d\t%d\t%d\n", static_cast<long long>(x.t_us), x.left_q16,
                  x.right_q16, x.left_counts, x.right_counts);
    out += buf;
  }
  return out;
}

bool parse_motor_samples(std::string_view text, MotorSamples& out, Error& err) {
  out = MotorSamples{};
  Lines lines{text};
  std::string_view line;
  if (!lines.next(line) || line != kMotorFormat)
    return fail(err, 1, "not a motor-samples file (expected the line '" + std::string(kMotorFormat) + "')");
  std::int64_t last_t = -1;
  while (lines.next(line)) {
    const int n = lines.number;
    const std::vector<std::string_view> f = split(line, '\t');
    if (f[0] == "units_per_mps" || f[0] == "counts_per_m") {
      double v = 0;
      if (f.size() != 2 || !to_double(f[1], v) || !(v > 0))
        return fail(err, n, std::string(f[0]) + ": expected a positive number");
      (f[0] == "units_per_mps" ? out.units_per_mps : out.counts_per_m) = v;
    } else if (f[0] == "meta") {
      if (!parse_meta(line, out.meta)) return fail(err, n, "meta: expected 'meta<TAB>KEY<TAB>VALUE'");
    } else if (f[0] == "step") {
      std::int64_t v[5];
      if (f.size() != 6) return fail(err, n, "step: expected 6 tab-separated fields");
      if (!to_int(f[1], 0, kMaxCount, v[0])) return fail(err, n, "step: T_US must be a non-negative integer");
      for (int k = 1; k < 5; ++k)
        if (!to_int(f[k + 1], INT32_MIN, INT32_MAX, v[k]))
          return fail(err, n, "step: field " + std::to_string(k + 2) + " is not a 32-bit integer");
      if (v[0] <= last_t) return fail(err, n, "step: times must increase");
      if (last_t >= 0 && v[0] - last_t > 1'000'000) return fail(err, n, "step: more than 1 s after the previous step");
      if (v[0] > 600'000'000) return fail(err, n, "step: more than 10 minutes into the run");
      last_t = v[0];
      out.samples.push_back({v[0], static_cast<std::int32_t>(v[1]), static_cast<std::int32_t>(v[2]),
                             static_cast<std::int32_t>(v[3]), static_cast<std::int32_t>(v[4])});
    } else {
      return fail(err, n, "unknown line '" + std::string(f[0]) + "'");
    }
  }
  if (!(out.units_per_mps > 0) || !(out.counts_per_m > 0))
    return fail(err, lines.number, "missing units_per_mps or counts_per_m");
  return true;
}

}  // namespace korevo::calibration
