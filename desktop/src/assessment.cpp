#include "korevo/desktop/assessment.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/threads.hpp"

namespace korevo::desktop {
namespace {

constexpr int kStageCount = 3;

struct LineResult {
  double oracle = 0;
  double fitness[kStageCount] = {0, 0, 0};
  double noisy[kStageCount] = {0, 0, 0};
  double transfer[kStageCount] = {-1, -1, -1};
  double stateless[kStageCount] = {-1, -1, -1};
};

// Whether the program reads what earlier frames left: the registers (READ)
// or its own last outputs (LASTOMEGA, LASTV).
bool reads_state(const Program& p) {
  for (int i = 0; i < p.count; ++i)
    if (p.op(i) == Op::READ || p.op(i) == Op::LASTOMEGA || p.op(i) == Op::LASTV) return true;
  return false;
}

}  // namespace

Assessment assess(const Program& program, const CostProfile& profile, const Twin& twin, const AssessmentConfig& c) {
  struct Item {
    std::size_t scenario;
    int line;
  };
  std::vector<Item> items;
  for (std::size_t s = 0; s < c.scenarios.size(); ++s)
    for (int k = 0; k < c.lines; ++k) items.push_back({s, k});
  std::vector<LineResult> results(items.size());
  const std::uint64_t seed = domain_seed(LineDomain::Assessment, c.seed);
  SimulationConfig clean;
  clean.seconds = c.seconds;
  clean.max_seconds = std::max(clean.max_seconds, c.seconds);
  SimulationConfig noisy = clean;
  noisy.noise.enabled = true;
  SimulationConfig transfer = noisy;
  transfer.motor_gain = c.transfer_motor_gain;
  RobotModel late = twin.robot();
  late.camera_latency_s += c.transfer_extra_latency_s;
  const Twin clean_twin = twin.with_simulation(clean).with_camera(kPlanarCamera);
  const Twin noisy_twin = clean_twin.with_simulation(noisy);
  const Twin transfer_twin = twin.with_simulation(transfer).with_robot(late).with_camera(kOsmesaCamera);

  const bool stateful = reads_state(program);
  std::atomic<std::size_t> next{0};
  std::mutex progress_mu;
  int done = 0;
  auto work = [&] {
    DesktopInterpreter interp(profile);
    for (std::size_t i = next++; i < items.size(); i = next++) {
      const Twin here = clean_twin.in_scenario(c.scenarios[items[i].scenario]);
      const Scenario sn = here.scenario(seed, items[i].line);
      std::unique_ptr<ViewCamera> planar = here.camera(sn.world);
      LineResult& r = results[i];
      r.oracle = here.at_stage(Stage::Gray).oracle(sn, *planar).fitness;
      const Twin noisy_here = noisy_twin.in_scenario(c.scenarios[items[i].scenario]);
      for (int s = 0; s < kStageCount; ++s) {
        Simulation sim = here.at_stage(kStages[s]).new_simulation(sn, *planar);
        r.fitness[s] = run_program(sim, program, *interp).fitness;
        Simulation with_noise = noisy_here.at_stage(kStages[s]).new_simulation(sn, *planar);
        r.noisy[s] = run_program(with_noise, program, *interp).fitness;
        if (stateful) {
          Simulation forgetting = here.at_stage(kStages[s]).new_simulation(sn, *planar);
          r.stateless[s] = run_program(forgetting, program, *interp, nullptr, true).fitness;
        }
      }
      if (c.transfer) {
        const Twin there = transfer_twin.in_scenario(c.scenarios[items[i].scenario]);
        std::unique_ptr<ViewCamera> gl = there.camera(sn.world);
        for (int s = 0; s < kStageCount; ++s) {
          Simulation sim = there.at_stage(kStages[s]).new_simulation(sn, *gl);
          r.transfer[s] = run_program(sim, program, *interp).fitness;
        }
      }
      if (c.progress) {
        const std::lock_guard<std::mutex> lock(progress_mu);
        c.progress(++done, static_cast<int>(items.size()));
      }
    }
  };
  int threads = c.threads > 0 ? c.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, items.size())));
  run_on_threads(threads, [&](int) { work(); });

  Assessment a;
  a.lines = c.lines;
  a.seed = c.seed;
  a.reads_state = stateful;
  for (std::size_t s = 0; s < c.scenarios.size(); ++s)
    for (int st = 0; st < kStageCount; ++st) {
      StageResult sr{c.scenarios[s], kStages[st]};
      double transfer_sum = 0, stateless_sum = 0;
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (items[i].scenario != s) continue;
        sr.fitness += results[i].fitness[st] / c.lines;
        stateless_sum += results[i].stateless[st] / c.lines;
        sr.noisy_fitness += results[i].noisy[st] / c.lines;
        sr.oracle += results[i].oracle / c.lines;
        transfer_sum += results[i].transfer[st] / c.lines;
      }
      if (c.transfer) sr.transfer_fitness = transfer_sum;
      if (stateful) sr.stateless_fitness = stateless_sum;
      a.stages.push_back(sr);
    }

  const OmegaResponse r = OmegaProbe(twin, seed, c).response(program, profile);
  a.omega_response = r.response;
  a.omega_response_offset_m = r.offset_m;
  a.omega_responds = r.responds;
  return a;
}

OmegaProbe::OmegaProbe(const Twin& twin, std::uint64_t lines_seed, const AssessmentConfig& c) : config_(c) {
  // The paper scenario's lines (the line in view), final stage, clean.
  SimulationConfig clean;
  clean.seconds = c.seconds;
  clean.max_seconds = std::max(clean.max_seconds, c.seconds);
  const Twin probe =
      twin.with_simulation(clean).with_camera(kPlanarCamera).in_scenario(ScenarioKind::Paper).at_stage(Stage::BlackFog);
  const CameraGeometry& g = probe.robot().camera;
  width_ = g.width, height_ = g.height;
  const std::size_t luma = static_cast<std::size_t>(width_) * height_;
  std::vector<std::uint8_t> frame(yuv420_bytes(g.width, g.height, g.width));
  frames_.reserve(static_cast<std::size_t>(std::max(0, c.probe_lines)) * c.probe_offsets_m.size() *
                  static_cast<std::size_t>(std::max(0, c.probe_points)) * 2 * luma);
  for (int k = 0; k < c.probe_lines; ++k) {
    const Scenario sn = probe.scenario(lines_seed, k);
    const std::unique_ptr<ViewCamera> camera = probe.camera(sn.world);
    const std::vector<Vec2>& line = sn.world.polyline;
    for (const double offset_m : c.probe_offsets_m)
      for (int p = 0; p < c.probe_points; ++p) {
        const std::size_t i =
            static_cast<std::size_t>((p + 0.5) / c.probe_points * static_cast<double>(line.size() - 2));
        const Vec2 t = (line[i + 1] - line[i]).normalized(), normal(-t.y(), t.x());  // normal: the line's left
        for (const int side : {1, -1}) {
          // side +1: the robot on the line's left, so the line is on its right.
          const Vec2 at = line[i] + side * offset_m * normal;
          camera->render_yuv420(Pose{at.x(), at.y(), std::atan2(t.y(), t.x())}, probe.view(), frame.data());
          frames_.insert(frames_.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(luma));
        }
      }
  }
}

OmegaResponse OmegaProbe::response(const Program& program, const CostProfile& profile) const {
  const AssessmentConfig& c = config_;
  DesktopInterpreter interp(profile);
  const std::size_t luma = static_cast<std::size_t>(width_) * height_;
  const std::uint8_t* view = frames_.data();
  // Per line and offset: omega with the line on the left minus omega with
  // it on the right, over the points (each view a fresh run's response).
  std::vector<double> sums(c.probe_offsets_m.size(), 0.0);
  for (int k = 0; k < c.probe_lines; ++k)
    for (std::size_t j = 0; j < sums.size(); ++j) {
      double left = 0, right = 0;
      for (int p = 0; p < c.probe_points; ++p)
        for (const int side : {1, -1}) {
          interp->set_image(view, width_, height_, width_);
          view += luma;
          interp->reset_state();
          const double omega = interp->run(program).omega / 65536.0;
          (side > 0 ? right : left) += omega;
        }
      sums[j] += c.probe_points > 0 ? (left - right) / c.probe_points : 0;
    }
  OmegaResponse out;
  for (std::size_t j = 0; j < sums.size(); ++j) {
    const double response = c.probe_lines > 0 ? sums[j] / c.probe_lines : 0;
    if (j == 0 || response > out.response) {
      out.response = response;
      out.offset_m = c.probe_offsets_m[j];
    }
  }
  out.responds = out.response >= c.probe_min_response;
  return out;
}

std::string format_assessment(const Assessment& a, const AssessmentConfig& c) {
  std::string out;
  char b[256];
  std::snprintf(b, sizeof b,
                "assessment: %d lines a scenario from assessment seed %llu (never drawn by evolution), "
                "%.0f s runs\n",
                a.lines, static_cast<unsigned long long>(a.seed), c.seconds);
  out += b;
  std::snprintf(b, sizeof b, "%-8s %-10s %8s %8s %7s %7s%s%s\n", "scenario", "stage", "fitness", "oracle", "share",
                "noisy", c.transfer ? "  transfer" : "",
                a.reads_state ? "  no state"
                : c.transfer  ? ""
                              : "          ");
  out += b;
  for (const StageResult& s : a.stages) {
    std::snprintf(b, sizeof b, "%-8s %-10s %8.3f %8.3f %6.1f%% %6.1f%%", scenario_name(s.scenario), stage_name(s.stage),
                  s.fitness, s.oracle, 100 * s.share(), 100 * s.noisy_share());
    out += b;
    if (c.transfer) {
      std::snprintf(b, sizeof b, " %8.1f%%", 100 * s.transfer_share());
      out += b;
    }
    if (a.reads_state) {
      std::snprintf(b, sizeof b, " %8.1f%%", 100 * s.stateless_share());
      out += b;
    }
    out += "\n";
  }
  out +=
      "noisy: the same runs with the noise envelope on (motor gains, camera noise, pose jitter), as evolution "
      "met them\n";
  out += a.reads_state ? "no state: the clean runs with READ, LASTOMEGA and LASTV zeroed before every frame (what the "
                         "program's memory is worth)\n"
                       : "state: the program reads none (READ, LASTOMEGA, LASTV): it acts on each frame alone\n";
  if (c.transfer) {
    std::snprintf(b, sizeof b,
                  "transfer: noise envelope on, OSMesa camera, wheels at %.0f%% of their set point, "
                  "camera %.0f ms later\n",
                  100 * c.transfer_motor_gain, 1000 * c.transfer_extra_latency_s);
    out += b;
  }
  std::snprintf(b, sizeof b,
                "omega response to the line: %+.3f rad/s (line on the left minus on the right, %.0f cm off, the "
                "largest of the probe's offsets; %s)\n",
                a.omega_response, 100 * a.omega_response_offset_m,
                a.omega_responds ? "omega follows the line" : "FLAG: omega does not respond to the line");
  out += b;
  return out;
}

}  // namespace korevo::desktop
