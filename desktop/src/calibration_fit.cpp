#include "korevo/desktop/calibration_fit.hpp"

#include "korevo/desktop/toml_patch.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "korevo/desktop/motor_model.hpp"
#include "korevo/hal/motors.hpp"

namespace korevo::desktop {
namespace {

bool is_leaf_entry(int e) {
  for (int s = 0; s < kSignatureCount; ++s)
    if (cost_entry(s) == e) return is_free_leaf(kSignatures[s].op);
  return false;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

bool fit_profile(const calibration::TimingSamples& in, const CostProfile& prior, ProfileFit& out, Error& err) {
  using calibration::SampleKind;
  out = ProfileFit{};
  out.profile = prior;
  out.profile.cpu_hz = in.cpu_hz;
  out.ops.resize(kCostEntryCount);
  for (int e = 0; e < kCostEntryCount; ++e)
    out.ops[e].prior_base = prior.op[e].base, out.ops[e].prior_per_pixel = prior.op[e].per_pixel_q8 / 256.0;
  out.readout.prior_base = prior.frame_readout.base;
  out.readout.prior_per_pixel = prior.frame_readout.per_pixel_q8 / 256.0;
  out.loop.prior_base = prior.loop_overhead_cycles;
  out.prior_motor_us = prior.motor_command_us;

  // The unknowns: a column for each coefficient some sample exercises.
  struct Column {
    int entry;  // cost entry, or -1 read-out, -2 loop
    bool per_pixel;
    double prior;
  };
  std::vector<Column> cols;
  std::vector<const calibration::TimingSample*> rows;
  std::vector<double> motor_us;
  for (const auto& s : in.samples) {
    if (s.kind == SampleKind::Motor)
      motor_us.push_back(static_cast<double>(s.total_ns) / 1000.0 / static_cast<double>(s.reps));
    else
      rows.push_back(&s);
  }
  auto used = [&](auto count) {
    for (const auto* s : rows)
      if (count(*s) != 0) return true;
    return false;
  };
  for (int e = 0; e < kCostEntryCount; ++e) {
    if (is_leaf_entry(e)) continue;
    if (used([&](const calibration::TimingSample& s) { return s.counts.ops.calls[e]; }))
      cols.push_back({e, false, out.ops[e].prior_base}), out.ops[e].measured = true;
    if (used([&](const calibration::TimingSample& s) { return s.counts.ops.pixels[e]; }))
      cols.push_back({e, true, out.ops[e].prior_per_pixel});
  }
  if (used([](const calibration::TimingSample& s) { return s.counts.readout_calls; }))
    cols.push_back({-1, false, out.readout.prior_base}), out.readout.measured = true;
  if (used([](const calibration::TimingSample& s) { return s.counts.readout_pixels; }))
    cols.push_back({-1, true, out.readout.prior_per_pixel});
  if (used([](const calibration::TimingSample& s) { return s.counts.loop_calls; }))
    cols.push_back({-2, false, out.loop.prior_base}), out.loop.measured = true;

  if (!motor_us.empty()) {
    out.motor_measured = true;
    out.motor_us = median(motor_us);
    out.profile.motor_command_us = static_cast<std::int32_t>(std::lround(out.motor_us));
  }
  if (rows.empty()) {
    if (out.motor_measured) return true;
    {
      err = Error{"", 0, 0, "no timing samples"};
      return false;
    }
  }

  // Rows: cycles of one repetition = sum(coefficient * count), weighted by
  // 1 / measured (relative errors: a 10 us primitive and a 10 ms one count
  // alike). Leaves are charged at the prior's cost and taken off. A sample
  // shorter than 20 clock ticks says nothing and is skipped.
  std::vector<const calibration::TimingSample*> kept;
  for (const auto* s : rows) {
    if (s->total_ns <= 0 || s->total_ns < 20 * in.clock_resolution_ns)
      ++out.skipped;
    else
      kept.push_back(s);
  }
  rows.swap(kept);
  if (rows.empty()) {
    err = Error{"", 0, 0,
                "no timing sample lasts 20 clock ticks (" + std::to_string(in.clock_resolution_ns) +
                    " ns each): nothing to fit"};
    return false;
  }
  const int n = static_cast<int>(rows.size()), m = static_cast<int>(cols.size());
  Eigen::MatrixXd a(n, m);
  Eigen::VectorXd y(n), prior_coef(m);
  for (int j = 0; j < m; ++j) prior_coef(j) = cols[j].prior;
  for (int i = 0; i < n; ++i) {
    const auto& s = *rows[i];
    double cycles = static_cast<double>(s.total_ns) / static_cast<double>(s.reps) * in.cpu_hz / 1e9;
    for (int e = 0; e < kCostEntryCount; ++e)
      if (is_leaf_entry(e))
        cycles -= prior.op[e].base * static_cast<double>(s.counts.ops.calls[e]) +
                  prior.op[e].per_pixel_q8 / 256.0 * static_cast<double>(s.counts.ops.pixels[e]);
    y(i) = std::max(cycles, 1.0);
    for (int j = 0; j < m; ++j) {
      const Column& c = cols[j];
      double x = 0;
      if (c.entry >= 0)
        x = static_cast<double>(c.per_pixel ? s.counts.ops.pixels[c.entry] : s.counts.ops.calls[c.entry]);
      else if (c.entry == -1)
        x = static_cast<double>(c.per_pixel ? s.counts.readout_pixels : s.counts.readout_calls);
      else
        x = static_cast<double>(s.counts.loop_calls);
      a(i, j) = x;
    }
  }
  const Eigen::VectorXd inv = y.cwiseInverse();
  // Can the samples tell the coefficients apart? (Not those of a HIL run:
  // every frame charges the same entries.) Rank of the relative rows with
  // the columns normalised.
  Eigen::MatrixXd rel_rows = inv.asDiagonal() * a;
  for (int j = 0; j < m; ++j) {
    const double norm = rel_rows.col(j).norm();
    if (norm > 0) rel_rows.col(j) /= norm;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> rank_qr(rel_rows);
  rank_qr.setThreshold(1e-6);
  out.separable = rank_qr.rank() == m;

  std::vector<double> rel(static_cast<std::size_t>(n));
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n), coef(m);
  // Huber weights on the residuals scaled by their MAD.
  auto reweight = [&](const Eigen::VectorXd& fitted) {
    const Eigen::VectorXd r = (fitted - y).cwiseProduct(inv);
    for (int i = 0; i < n; ++i) rel[i] = std::abs(r(i));
    const double scale = std::max(1.4826 * median(rel), 1e-4);
    for (int i = 0; i < n; ++i) w(i) = std::min(1.0, 1.345 * scale / std::max(rel[i], 1e-12));
  };
  if (out.separable) {
    // Iteratively reweighted least squares (rows scaled by sqrt(w): the
    // Huber loss), inside a non-negativity active set: a coefficient that
    // comes out negative is fixed at 0 and the others are fitted again.
    std::vector<bool> active(static_cast<std::size_t>(m), true);
    for (int round = 0; round <= m; ++round) {
      std::vector<int> idx;
      for (int j = 0; j < m; ++j)
        if (active[j]) idx.push_back(j);
      Eigen::MatrixXd sub(n, static_cast<int>(idx.size()));
      for (int k = 0; k < static_cast<int>(idx.size()); ++k) sub.col(k) = a.col(idx[k]);
      Eigen::VectorXd c(static_cast<int>(idx.size()));
      w.setOnes();
      for (int iter = 0; iter < 20; ++iter) {
        const Eigen::VectorXd rw = w.cwiseSqrt().cwiseProduct(inv);
        c = (rw.asDiagonal() * sub).colPivHouseholderQr().solve(rw.asDiagonal() * y);
        reweight(sub * c);
      }
      coef.setZero();
      bool negative = false;
      for (int k = 0; k < static_cast<int>(idx.size()); ++k) {
        coef(idx[k]) = c(k);
        if (c(k) < 0) active[idx[k]] = false, negative = true, ++out.clamped;
      }
      if (!negative) break;
    }
    coef = coef.cwiseMax(0.0);
  } else {
    // Scale the prior instead: one robust factor for the program's entries,
    // one for the read-out, one for the loop, from the samples of each kind.
    const int groups[3] = {0, -1, -2};
    for (const int g : groups) {
      std::vector<double> ratios;
      for (int i = 0; i < n; ++i) {
        double in_group = 0, rest = 0;
        for (int j = 0; j < m; ++j) {
          const bool mine = g == 0 ? cols[j].entry >= 0 : cols[j].entry == g;
          (mine ? in_group : rest) += a(i, j) * prior_coef(j);
        }
        if (in_group > 0) ratios.push_back((y(i) - rest) / in_group);
      }
      const double factor = std::max(0.0, median(ratios));
      for (int j = 0; j < m; ++j)
        if (g == 0 ? cols[j].entry >= 0 : cols[j].entry == g) coef(j) = prior_coef(j) * factor;
      if (g == 0) out.scale_program = factor;
      if (g == -1) out.scale_readout = factor;
    }
    reweight(a * coef);
  }
  out.samples = n;
  out.median_residual = median(rel);
  out.max_residual = *std::max_element(rel.begin(), rel.end());
  for (int i = 0; i < n; ++i) out.outliers += w(i) < 0.5;
  for (int j = 0; j < m; ++j) {
    const Column& c = cols[j];
    EntryFit& f = c.entry >= 0 ? out.ops[c.entry] : c.entry == -1 ? out.readout : out.loop;
    (c.per_pixel ? f.per_pixel : f.base) = coef(j);
  }
  auto term = [](const EntryFit& f) {
    return CostTerm{static_cast<std::int32_t>(std::lround(std::min(f.base, 1e9))),
                    static_cast<std::int32_t>(std::lround(std::min(f.per_pixel, 1e6) * 256))};
  };
  for (int e = 0; e < kCostEntryCount; ++e)
    if (out.ops[e].measured)
      out.profile.op[e] = term(out.ops[e]);
    else
      out.ops[e].base = out.ops[e].prior_base, out.ops[e].per_pixel = out.ops[e].prior_per_pixel;
  if (out.readout.measured) out.profile.frame_readout = term(out.readout);
  if (out.loop.measured)
    out.profile.loop_overhead_cycles = static_cast<std::int32_t>(std::lround(std::min(out.loop.base, 1e9)));
  return true;
}

std::string profile_comparison(const ProfileFit& fit, long pixels) {
  std::ostringstream s;
  char row[256];
  s << "| entry | prior base | measured base | prior /pixel | measured /pixel | prior at " << pixels
    << " px | measured at " << pixels << " px | measured / prior |\n|---|---|---|---|---|---|---|---|\n";
  auto line = [&](const char* name, const EntryFit& f, bool pp) {
    const double px = pp ? static_cast<double>(pixels) : 0;
    const double p = f.prior_base + f.prior_per_pixel * px, q = f.base + f.per_pixel * px;
    if (!f.measured) {
      std::snprintf(row, sizeof row, "| %s | %.0f | not measured | %.2f | | %.0f | | |\n", name, f.prior_base,
                    f.prior_per_pixel, p);
    } else {
      std::snprintf(row, sizeof row, "| %s | %.0f | %.0f | %.2f | %.2f | %.0f | %.0f | %.2f |\n", name, f.prior_base,
                    f.base, f.prior_per_pixel, f.per_pixel, p, q, p > 0 ? q / p : 0.0);
    }
    s << row;
  };
  char name[24];
  for (int e = 0; e < kCostEntryCount; ++e) {
    if (is_leaf_entry(e)) continue;
    cost_entry_name(e, name);
    const bool pp = fit.ops[e].per_pixel > 0 || fit.ops[e].prior_per_pixel > 0;
    line(name, fit.ops[e], pp);
  }
  line("frame read-out", fit.readout, true);
  line("loop overhead", fit.loop, false);
  if (fit.motor_measured)
    std::snprintf(row, sizeof row, "| motor set points (us) | %.0f | %.0f | | | | | %.2f |\n", fit.prior_motor_us,
                  fit.motor_us, fit.prior_motor_us > 0 ? fit.motor_us / fit.prior_motor_us : 0.0);
  else
    std::snprintf(row, sizeof row, "| motor set points (us) | %.0f | not measured | | | | | |\n", fit.prior_motor_us);
  s << row;
  return s.str();
}

namespace {

// Mean squared difference between the simulated and the measured positions
// (m, from the first sample) of one wheel, under parameters
// p = {gain, log lag, log acceleration, latency}.
double wheel_error(const calibration::MotorSamples& ms, int wheel, const std::vector<double>& measured_m,
                   const std::array<double, 4>& p, double max_speed) {
  if (p[3] < 0 || p[3] > 0.2 || p[0] <= 0) return 1e30;
  MotorParameters mp;
  mp.lag_s = std::exp(p[1]);
  mp.acceleration_mps2 = std::exp(p[2]);
  mp.latency_s = p[3];
  mp.max_speed_mps = 10 * max_speed;  // the steps stay below saturation
  const double step = 0.001;
  MotorModel model(mp, step);
  const auto& s = ms.samples;
  const std::int64_t step_ns = 1'000'000;
  std::int64_t t = 0;
  double pos = 0, err = 0;
  std::int32_t last = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::int64_t tk = s[k].t_us * 1000;
    const std::int32_t set = wheel ? s[k].right_q16 : s[k].left_q16;
    // A new set point was written just after the previous sample was read.
    if (k == 0 || set != last) model.command(k ? std::max(t, s[k - 1].t_us * 1000) : t, p[0] * set / 65536.0);
    last = set;
    while (t + step_ns <= tk) {
      t += step_ns;
      model.step(t);
      pos += model.speed() * step;
    }
    err += (pos - measured_m[k]) * (pos - measured_m[k]);
  }
  return err / static_cast<double>(s.size());
}

// Nelder-Mead on f from x0 with initial steps d.
std::array<double, 4> minimise(const std::function<double(const std::array<double, 4>&)>& f, std::array<double, 4> x0,
                               const std::array<double, 4>& d, int iterations) {
  constexpr int kN = 4;
  std::array<std::array<double, 4>, kN + 1> x;
  std::array<double, kN + 1> fx;
  for (int i = 0; i <= kN; ++i) {
    x[i] = x0;
    if (i) x[i][i - 1] += d[i - 1];
    fx[i] = f(x[i]);
  }
  for (int it = 0; it < iterations; ++it) {
    std::array<int, kN + 1> order;
    for (int i = 0; i <= kN; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[kN], second = order[kN - 1];
    std::array<double, 4> c{};
    for (int i = 0; i <= kN; ++i)
      if (i != worst)
        for (int k = 0; k < kN; ++k) c[k] += x[i][k] / kN;
    auto along = [&](double t) {
      std::array<double, 4> p;
      for (int k = 0; k < kN; ++k) p[k] = c[k] + t * (x[worst][k] - c[k]);
      return p;
    };
    const auto r = along(-1);
    const double fr = f(r);
    if (fr < fx[best]) {
      const auto e = along(-2);
      const double fe = f(e);
      if (fe < fr)
        x[worst] = e, fx[worst] = fe;
      else
        x[worst] = r, fx[worst] = fr;
    } else if (fr < fx[second]) {
      x[worst] = r, fx[worst] = fr;
    } else {
      const auto k = along(0.5);
      const double fk = f(k);
      if (fk < fx[worst]) {
        x[worst] = k, fx[worst] = fk;
      } else {
        for (int i = 0; i <= kN; ++i)
          if (i != best) {
            for (int j = 0; j < kN; ++j) x[i][j] = x[best][j] + 0.5 * (x[i][j] - x[best][j]);
            fx[i] = f(x[i]);
          }
      }
    }
  }
  int best = 0;
  for (int i = 1; i <= kN; ++i)
    if (fx[i] < fx[best]) best = i;
  return x[best];
}

}  // namespace

bool fit_motors(const calibration::MotorSamples& ms, double max_speed, MotorFit& out, Error& err) {
  out = MotorFit{};
  if (ms.samples.size() < 50) {
    err = Error{"", 0, 0, "fewer than 50 motor samples"};
    return false;
  }
  bool moved = false;
  for (const auto& s : ms.samples) moved = moved || s.left_q16 != 0 || s.right_q16 != 0;
  if (!moved) {
    err = Error{"", 0, 0, "no sample commands a speed"};
    return false;
  }
  const auto& s = ms.samples;
  for (int wheel = 0; wheel < 2; ++wheel) {
    auto counts = [&](std::size_t k) { return wheel ? s[k].right_counts : s[k].left_counts; };
    auto set_point = [&](std::size_t k) { return wheel ? s[k].right_q16 : s[k].left_q16; };
    std::vector<double> measured_m(s.size(), 0.0);
    for (std::size_t k = 1; k < s.size(); ++k)
      measured_m[k] = measured_m[k - 1] + hal::counts_delta(counts(k), counts(k - 1)) / ms.counts_per_m;
    // The gain first, from the settled part of each hold (0.4 s after the
    // set point changed): least squares of measured on commanded speed.
    double sxy = 0, sxx = 0;
    std::int64_t changed_us = 0;
    for (std::size_t k = 1; k < s.size(); ++k) {
      if (set_point(k) != set_point(k - 1)) changed_us = s[k].t_us;
      if (set_point(k) == 0 || s[k].t_us - changed_us < 400'000) continue;
      const double dt = static_cast<double>(s[k].t_us - s[k - 1].t_us) * 1e-6;
      const double v = (measured_m[k] - measured_m[k - 1]) / dt;
      const double c = set_point(k) / 65536.0;
      sxy += v * c, sxx += c * c;
    }
    const double g0 = sxx > 0 && sxy > 0 ? sxy / sxx : 1.0;
    auto f = [&](const std::array<double, 4>& p) { return wheel_error(ms, wheel, measured_m, p, max_speed); };
    std::array<double, 4> p{g0, std::log(0.05), std::log(1.0), 0.005};
    for (int restart = 0; restart < 6; ++restart) p = minimise(f, p, {0.05, 0.7, 0.7, 0.01}, 200);
    WheelFit& w = out.wheel[wheel];
    w.gain = p[0];
    w.lag_s = std::exp(p[1]);
    w.acceleration_mps2 = std::exp(p[2]);
    w.latency_s = p[3];
    w.rms_m = std::sqrt(f(p));
  }
  const double gain = (out.wheel[0].gain + out.wheel[1].gain) / 2;
  out.units_per_mps = ms.units_per_mps / gain;
  out.lag_s = (out.wheel[0].lag_s + out.wheel[1].lag_s) / 2;
  out.acceleration_mps2 = (out.wheel[0].acceleration_mps2 + out.wheel[1].acceleration_mps2) / 2;
  out.latency_s = (out.wheel[0].latency_s + out.wheel[1].latency_s) / 2;
  return true;
}

std::string with_motor_fit(const std::string& text, const MotorFit& fit, const std::string& source) {
  char v[4][64];
  std::snprintf(v[0], sizeof v[0], "%.1f", fit.units_per_mps);
  std::snprintf(v[1], sizeof v[1], "%.4f", fit.lag_s);
  std::snprintf(v[2], sizeof v[2], "%.3f", fit.acceleration_mps2);
  std::snprintf(v[3], sizeof v[3], "%.2f", fit.latency_s * 1000);
  return with_toml_values(text,
                          {{"motors", "units_per_mps", v[0]},
                           {"motors", "lag_s", v[1]},
                           {"motors", "acceleration_mps2", v[2]},
                           {"motors", "command_latency_ms", v[3]}},
                          "fitted by korevo fit-motors from " + source);
}

}  // namespace korevo::desktop
