#pragma once
// Assessing a program as its user would meet it: its share of the oracle on
// lines that evolution never draws (LineDomain::Assessment), in every stage
// (gray, black, black + fog) of each scenario, clean and with the noise
// envelope evolution met; a transfer column with what the real robot
// changes (the noise envelope, the OSMesa camera, slower wheels, a later
// frame); and a behavioural probe of whether omega answers the line at all,
// which no syntactic check can tell ((MUL 0 (CoGH IMAGE)) reads the image
// and never steers).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/kinematics.hpp"
#include "korevo/core/program.hpp"
#include "korevo/desktop/twin.hpp"

namespace korevo::desktop {

struct AssessmentConfig {
  std::uint64_t seed = 1;  // of the assessment lines (LineDomain::Assessment: disjoint from evolution's)
  int lines = 30;          // lines per scenario; each line is met in every stage
  double seconds = 20.0;   // test time of a run
  std::vector<ScenarioKind> scenarios{ScenarioKind::Paper, ScenarioKind::Search};
  bool transfer = true;                     // the transfer column (slower: the OSMesa camera)
  double transfer_motor_gain = 0.9;         // wheels 10% slower than commanded
  double transfer_extra_latency_s = 0.033;  // one frame later
  int threads = 0;                          // 0: all cores
  // Called after each line of a scenario is done (from the worker threads,
  // one call at a time): lines done and lines in all, for a progress line.
  std::function<void(int done, int total)> progress;
  // The behavioural probe: poses on `probe_lines` lines, `probe_points` along
  // each, the robot at each of `probe_offsets_m` to either side of the line,
  // heading along it; at some offset, omega must differ by
  // `probe_min_response` rad/s on average between the line on its left and
  // the line on its right. Several offsets, because a follower that switches
  // between branches (on a comparison of two centres of gravity, say) may
  // steer only once the line is far enough off centre.
  int probe_lines = 10, probe_points = 10;
  std::vector<double> probe_offsets_m{0.02, 0.04, 0.08, 0.12};
  double probe_min_response = 0.1;
};

struct StageResult {
  ScenarioKind scenario;
  Stage stage;
  double fitness = 0, oracle = 0;  // means over the lines
  // The same runs with the noise envelope on: a program that leans on the
  // noise evolution met (STDV of a flat floor, say) scores far apart.
  double noisy_fitness = 0;
  double transfer_fitness = -1;  // < 0: not measured
  // The same clean runs with READ, LASTOMEGA and LASTV zeroed before every
  // frame: what the program's memory is worth (< 0: it reads none).
  double stateless_fitness = -1;
  double share() const { return oracle > 0 ? fitness / oracle : 0; }
  double noisy_share() const { return oracle > 0 ? noisy_fitness / oracle : 0; }
  double transfer_share() const { return oracle > 0 && transfer_fitness >= 0 ? transfer_fitness / oracle : -1; }
  double stateless_share() const { return oracle > 0 && stateless_fitness >= 0 ? stateless_fitness / oracle : -1; }
};

struct Assessment {
  std::vector<StageResult> stages;  // scenario-major, stages in order gray, black, black+fog
  // omega with the line on the robot's left minus omega with it on the
  // right, rad/s, in the final stage (black + fog), at the probe's offset
  // where it is largest: a follower turns towards the line (> 0).
  double omega_response = 0;
  double omega_response_offset_m = 0;  // that offset
  bool omega_responds = false;
  bool reads_state = false;  // some node is READ, LASTOMEGA or LASTV: the "no state" column is measured
  int lines = 0;
  std::uint64_t seed = 0;
};

// The behavioural probe alone (AssessmentConfig's probe_*), on the paper
// scenario's lines of `lines_seed` (a domain seed: the assessment's, or the
// validation lines' when evolution picks its best), final stage, clean.
struct OmegaResponse {
  double response = 0;  // rad/s, at the offset where it is largest
  double offset_m = 0;
  bool responds = false;  // response >= probe_min_response
};
// The probe's views depend on the lines and the poses, not on the program:
// they are rendered once (luma planes, in the order they are run), so that
// a pick probing many candidates builds each line's world and camera once.
class OmegaProbe {
 public:
  OmegaProbe(const Twin& twin, std::uint64_t lines_seed, const AssessmentConfig& config);
  OmegaResponse response(const Program& program, const CostProfile& profile) const;

 private:
  AssessmentConfig config_;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> frames_;
};

// The twin gives the robot and the world (its scenario, stage, simulation
// settings and camera are the assessment's own).
Assessment assess(const Program& program, const CostProfile& profile, const Twin& twin, const AssessmentConfig& config);

// The assessment as a table for people (and the file beside best.kvp).
std::string format_assessment(const Assessment& a, const AssessmentConfig& config);

}  // namespace korevo::desktop
