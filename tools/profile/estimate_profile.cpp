// korevo-estimate-profile: the shipped PXA255 cost profile, estimated from the
// instructions the ARM build executes under qemu-arm -cpu pxa255.
//
// For every cost entry it runs korevo-cost-harness under qemu with
// `-d in_asm,exec,nochain`, streams the log through a counter (the log is never
// stored), weighs each executed instruction with the XScale model
// (xscale_model.hpp), and takes the difference between a program with the
// entry and its baseline without it, and between 3 and 1 repetitions (which
// removes start-up). Matrix entries are measured at three image sizes and
// fitted as base + per_pixel * pixels by least squares. --check compares a
// committed profile with that estimate; --measure counts one program at one
// size beside what a profile charges for it (data-dependent kernels).
// Convention: leaves (constants, IMAGE, masks) cost nothing; each primitive's
// base includes the dispatch of its arguments, which is exact for whole trees.
#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "korevo/calibration/camera_like_frame.hpp"
#include "korevo/calibration/plan.hpp"
#include "korevo/config/config.hpp"
#include "korevo/core/cost_profile.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/files/file_write.hpp"
#include "xscale_model.hpp"

namespace korevo::profile {
namespace {

struct Counts {
  std::array<std::int64_t, kInsnClassCount> insns{};
  std::int64_t cycles_x10 = 0;
  std::int64_t total() const {
    std::int64_t t = 0;
    for (auto n : insns) t += n;
    return t;
  }
  Counts operator-(const Counts& o) const {
    Counts r;
    for (int i = 0; i < kInsnClassCount; ++i) r.insns[i] = insns[i] - o.insns[i];
    r.cycles_x10 = cycles_x10 - o.cycles_x10;
    return r;
  }
};

// Counts executed instructions from qemu's in_asm + exec log, line by line.
class LogCounter {
 public:
  void line(std::string_view l) {
    if (l.substr(0, 4) == "IN: " || l == "IN:") {
      expecting_first_ = true;
      current_ = nullptr;
    } else if (l.size() > 2 && l[0] == '0' && l[1] == 'x') {
      instruction(l);
    } else if (l.substr(0, 6) == "Trace ") {
      current_ = nullptr;
      executed(l);
    } else {
      current_ = nullptr;
    }
  }
  const Counts& counts() const { return counts_; }

 private:
  // "0x00010420:  e3a0b000  mov      fp, #0"
  void instruction(std::string_view l) {
    const auto colon = l.find(':');
    if (colon == std::string_view::npos) return;
    const std::uint32_t pc = static_cast<std::uint32_t>(std::stoul(std::string(l.substr(2, colon - 2)), nullptr, 16));
    if (expecting_first_) {
      current_ = &blocks_[pc];
      current_->clear();  // a retranslation replaces the block
      expecting_first_ = false;
    }
    if (!current_) return;
    std::string_view rest = l.substr(colon + 1);
    auto skip = [](std::string_view& s) {
      while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    };
    skip(rest);
    rest.remove_prefix(std::min(rest.find(' '), rest.size()));  // the encoding
    skip(rest);
    const auto sp = rest.find(' ');
    std::string_view mnemonic = rest.substr(0, sp);
    std::string_view ops = sp == std::string_view::npos ? std::string_view{} : rest.substr(sp);
    skip(ops);
    current_->push_back(classify(mnemonic, ops));
  }
  // "Trace 0: 0x7f.. [000004a0/000106b0/00000000/00000200] sym": the pc is the 2nd field.
  void executed(std::string_view l) {
    const auto open = l.find('[');
    if (open == std::string_view::npos) return;
    const auto slash = l.find('/', open);
    const auto slash2 = l.find('/', slash + 1);
    if (slash == std::string_view::npos || slash2 == std::string_view::npos) return;
    const std::uint32_t pc =
        static_cast<std::uint32_t>(std::stoul(std::string(l.substr(slash + 1, slash2 - slash - 1)), nullptr, 16));
    const auto it = blocks_.find(pc);
    if (it == blocks_.end()) return;
    for (const Classified& c : it->second) {
      ++counts_.insns[static_cast<int>(c.cls)];
      counts_.cycles_x10 += cycles_x10(c);
    }
  }

  std::map<std::uint32_t, std::vector<Classified>> blocks_;
  std::vector<Classified>* current_ = nullptr;
  bool expecting_first_ = false;
  Counts counts_;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Runner {
  std::string qemu, harness;
  int runs = 0;

  Counts run(const std::string& what, int w, int h, int reps) {
    const std::string cmd = qemu + " -cpu pxa255 -d in_asm,exec,nochain -D /dev/stdout " + shell_quote(harness) + " " +
                            shell_quote(what) + " " + std::to_string(w) + " " + std::to_string(h) + " " +
                            std::to_string(reps) + " 2>/dev/null";
    FILE* log = popen(cmd.c_str(), "r");
    if (!log) throw std::runtime_error("cannot start: " + cmd);
    LogCounter counter;
    char* buf = nullptr;
    std::size_t cap = 0;
    ssize_t len;
    while ((len = getline(&buf, &cap, log)) > 0) {
      std::string_view l(buf, static_cast<std::size_t>(len));
      while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.remove_suffix(1);
      counter.line(l);
    }
    std::free(buf);
    if (pclose(log) != 0) throw std::runtime_error("qemu or the harness failed: " + cmd);
    ++runs;
    return counter.counts();
  }
  // One evaluation's counts: (3 runs - 1 run) / 2.
  Counts per_run(const std::string& what, int w, int h) {
    Counts d = run(what, w, h, 3) - run(what, w, h, 1);
    for (auto& n : d.insns) n /= 2;
    d.cycles_x10 /= 2;
    return d;
  }
};

struct Fit {
  double base = 0, per_pixel = 0;            // cycles
  double insn_base = 0, insn_per_pixel = 0;  // instructions
  double residual = 0;                       // largest |fit - measured| / measured
};

// Least-squares line through (pixels, value).
void line_fit(const std::vector<double>& x, const std::vector<double>& y, double& a, double& b) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  a = (sy - b * sx) / n;
}

const int kSizes[3][2] = {{16, 12}, {32, 24}, {48, 36}};

Fit measure(Runner& r, const std::string& with, const std::string& without, bool per_pixel) {
  Fit f;
  if (!per_pixel) {
    Counts c = r.per_run(with, 16, 12);
    if (!without.empty()) c = c - r.per_run(without, 16, 12);
    f.base = static_cast<double>(c.cycles_x10) / 10.0;
    f.insn_base = static_cast<double>(c.total());
    return f;
  }
  std::vector<double> px, cyc, ins;
  for (const auto& s : kSizes) {
    const Counts c = r.per_run(with, s[0], s[1]) - (without.empty() ? Counts{} : r.per_run(without, s[0], s[1]));
    px.push_back(s[0] * s[1]);
    cyc.push_back(static_cast<double>(c.cycles_x10) / 10.0);
    ins.push_back(static_cast<double>(c.total()));
  }
  line_fit(px, cyc, f.base, f.per_pixel);
  line_fit(px, ins, f.insn_base, f.insn_per_pixel);
  for (std::size_t i = 0; i < px.size(); ++i)
    f.residual = std::max(f.residual, std::abs(f.base + f.per_pixel * px[i] - cyc[i]) / std::max(1.0, cyc[i]));
  // Measurement noise can tilt a near-flat line below zero: costs are never negative.
  f.base = std::max(0.0, f.base);
  f.per_pixel = std::max(0.0, f.per_pixel);
  return f;
}

}  // namespace
}  // namespace korevo::profile

namespace korevo::profile {
namespace {

// --check: the committed profile against what the code executes, entry by
// entry. The estimate is deterministic (instruction counts), so a difference
// beyond rounding and the fit's residual means the code changed and the
// profile was not re-estimated.
bool agrees(const CostTerm& committed, const Fit& f, const char* name) {
  const double base_tol = std::max(8.0, 0.02 * f.base);
  const double pp_tol = std::max(0.05, (0.02 + f.residual) * f.per_pixel);
  const double pp = committed.per_pixel_q8 / 256.0;
  if (std::abs(committed.base - f.base) <= base_tol && std::abs(pp - f.per_pixel) <= pp_tol) return true;
  std::fprintf(stderr, "%s: the profile says base %d, per_pixel %.2f; the code executes base %.0f, per_pixel %.2f\n",
               name, committed.base, pp, f.base, f.per_pixel);
  return false;
}

// --measure: one program against its baseline at one image size, on the
// harness's camera-like frame: what the ARM code executes (instructions and
// modelled cycles) beside what a profile charges for it, so that a kernel
// whose time depends on the data can be compared with its charge.
int measure_one(Runner& r, const std::string& with, const std::string& without, int w, int h,
                const std::string& profile_path) {
  const Counts c = r.per_run(with, w, h) - r.per_run(without, w, h);
  const double pixels = static_cast<double>(w) * h;
  const double cycles = static_cast<double>(c.cycles_x10) / 10.0;
  std::printf("%s less %s at %dx%d: %lld instructions (%.1f a pixel), %.0f modelled cycles (%.1f a pixel)\n",
              with.c_str(), without.c_str(), w, h, static_cast<long long>(c.total()),
              static_cast<double>(c.total()) / pixels, cycles, cycles / pixels);
  if (profile_path.empty()) return 0;
  CostProfile profile{};
  config::ProfileInfo info;
  Error err;
  if (!config::load_profile(profile_path, profile, info, err)) throw std::runtime_error(err.to_string());
  const std::vector<std::uint8_t> img = calibration::camera_like_frame(w, h, 12345);
  auto interp = std::make_unique<Interpreter>(profile);
  if (!interp->set_image(img.data(), w, h, w)) throw std::runtime_error("image size out of range");
  std::int64_t charged = 0;
  for (const std::string* e : {&with, &without}) {
    auto p = std::make_unique<Program>();
    if (!parse_expression(*e, *p, err, "expression")) throw std::runtime_error(err.to_string());
    const EvalResult res = interp->run(*p);
    if (!res.ok) throw std::runtime_error(*e + " does not run");
    charged += e == &with ? res.cycles : -res.cycles;
  }
  std::printf("charged by %s: %lld cycles (%.1f a pixel), %.2f times the modelled cycles\n", profile_path.c_str(),
              static_cast<long long>(charged), static_cast<double>(charged) / pixels,
              static_cast<double>(charged) / std::max(1.0, cycles));
  return 0;
}

}  // namespace
}  // namespace korevo::profile

int main(int argc, char** argv) {
  using namespace korevo;
  using namespace korevo::profile;
  CLI::App app{
      "Estimate the PXA255 cost profile from instructions executed under qemu-arm -cpu pxa255, check "
      "a committed profile against the code, or measure one program against a profile's charge"};
  std::string harness, qemu = "qemu-arm", out, report, check;
  std::vector<std::string> entries;
  app.add_option("--harness", harness, "korevo-cost-harness of the XScale build")->required();
  app.add_option("--qemu", qemu, "user-mode emulator")->capture_default_str();
  auto* out_opt = app.add_option("--out", out, "profile to write (TOML)");
  app.add_option("--report", report, "Markdown table of instructions and cycles per entry");
  auto* check_opt =
      app.add_option("--check", check,
                     "instead of writing a profile, compare this one with the code's estimate (exit 1, naming each "
                     "entry that differs by more than 2% or 8 cycles beyond the fit's residual)")
          ->excludes(out_opt);
  app.add_option("--entries", entries, "with --check: only these entries (names as in the profile: ROOT ADD.SM ...)")
      ->delimiter(',');
  std::string measured, baseline = "(ROOT (MMEAN IMAGE) 0)", size = "160x120", charged_by;
  app.add_option("--measure", measured,
                 "instead: count one program (an expression) less --baseline at --size on the camera-like frame, "
                 "and with --profile what that profile charges for it")
      ->excludes(out_opt)
      ->excludes(check_opt);
  app.add_option("--baseline", baseline, "with --measure: the program subtracted")->capture_default_str();
  app.add_option("--size", size, "with --measure: the image, WxH")->capture_default_str();
  app.add_option("--profile", charged_by, "with --measure: the profile whose charge is printed beside the count");
  CLI11_PARSE(app, argc, argv);
  if (!measured.empty()) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1) {
      std::fprintf(stderr, "korevo-estimate-profile: --size %s: expected WxH, e.g. 160x120\n", size.c_str());
      return 2;
    }
    try {
      Runner r{qemu, harness};
      return measure_one(r, measured, baseline, w, h, charged_by);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "korevo-estimate-profile: %s\n", e.what());
      return 1;
    }
  }
  if (out.empty() == check.empty()) {
    std::fprintf(stderr, "korevo-estimate-profile: give --out (estimate), --check (compare) or --measure\n");
    return 2;
  }

  try {
    Runner r{qemu, harness};
    CostProfile p{};
    CostProfile committed{};
    if (!check.empty()) {
      config::ProfileInfo info;
      Error err;
      if (!config::load_profile(check, committed, info, err)) throw std::runtime_error(err.to_string());
    }
    const std::set<std::string> selected(entries.begin(), entries.end());
    std::set<std::string> unmeasured = selected;
    int checked = 0, differing = 0;
    std::ostringstream table;
    table << "| entry | base cycles | cycles / pixel | instructions / pixel | fit residual |\n|---|---|---|---|---|\n";
    for (const calibration::CostPlan& plan : calibration::cost_plans()) {
      char entry_name[24];
      cost_entry_name(plan.entry, entry_name);
      if (!check.empty() && !selected.empty() && !selected.count(entry_name)) continue;
      unmeasured.erase(entry_name);
      const Fit f = measure(r, plan.with, plan.without, plan.per_pixel);
      if (!check.empty()) {
        ++checked;
        differing += agrees(committed.op[plan.entry], f, entry_name) ? 0 : 1;
        continue;
      }
      p.op[plan.entry].base = static_cast<std::int32_t>(std::lround(f.base));
      p.op[plan.entry].per_pixel_q8 = static_cast<std::int32_t>(std::lround(f.per_pixel * 256));
      char name[24];
      cost_entry_name(plan.entry, name);
      char row[200];
      std::snprintf(row, sizeof row, "| %s | %.0f | %.2f | %.2f | %.1f%% |\n", name, f.base, f.per_pixel,
                    f.insn_per_pixel, 100 * f.residual);
      table << row;
      std::fprintf(stderr, "%s", row);
    }
    if (!check.empty()) {
      if (!selected.empty())
        for (const std::string& unknown : unmeasured) throw std::runtime_error("no measured cost entry " + unknown);
      if (differing > 0) {
        std::fprintf(stderr, "%s disagrees with the code in %d of %d entries: re-run scripts/estimate-profile.sh\n",
                     check.c_str(), differing, checked);
        return 1;
      }
      std::printf("%s agrees with the code in the %d entries checked (%d qemu runs)\n", check.c_str(), checked, r.runs);
      return 0;
    }
    // The frame read-out: set_image, per pixel.
    std::vector<double> px, cyc;
    for (const auto& s : kSizes) {
      Counts c = r.run("--readout", s[0], s[1], 3) - r.run("--readout", s[0], s[1], 1);
      px.push_back(s[0] * s[1]);
      cyc.push_back(static_cast<double>(c.cycles_x10) / 20.0);
    }
    double a, b;
    line_fit(px, cyc, a, b);
    p.frame_readout = {static_cast<std::int32_t>(std::lround(std::max(0.0, a))),
                       static_cast<std::int32_t>(std::lround(b * 256))};
    // Not measurable here: the controller loop's own work (an assumption until
    // the loop is measured on the robot) and the I2C set points of both motors:
    // one 6-byte write each at 100 kHz, 9 bits a byte plus start and stop.
    p.loop_overhead_cycles = 20000;
    p.motor_command_us = 2 * (6 * 9 + 2) * 10;
    p.cpu_hz = 400'000'000;
    config::ProfileInfo info{"estimated",
                             "Estimated from instructions executed under qemu-arm -cpu pxa255 with the static XScale "
                             "model of tools/profile/xscale_model.hpp; no cache misses; loop overhead and motor I2C "
                             "time assumed. Regenerate: scripts/estimate-profile.sh"};
    Error err;
    if (!files::write_file(out, config::format_profile(p, info), err) ||
        (!report.empty() && !files::write_file(report, table.str(), err)))
      throw std::runtime_error(err.to_string());
    std::fprintf(stderr, "wrote %s after %d qemu runs\n", out.c_str(), r.runs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "korevo-estimate-profile: %s\n", e.what());
    return 1;
  }
  return 0;
}
