// Whole runs: determinism (the same program and seed give bit-identical
// trajectories and fitness on every run and on any thread), the hand-written
// reference controller against the oracle, and no heap allocation per
// simulated step.
#include <gtest/gtest.h>

#include <thread>

#include "../support/counting_allocator.hpp"
#include "korevo/files/core_files.hpp"
#include "korevo/config/config.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/assessment.hpp"
#include "korevo/desktop/planar_camera.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/twin.hpp"
#include "korevo/hal/simulated_board.hpp"

namespace korevo::desktop {
namespace {

struct Fixture {
  config::RobotSetup robot;
  RobotModel model;
  Program reference;
};

const Fixture& fixture() {
  static const Fixture s = [] {
    Fixture out;
    Error err;
    const std::string root = KOREVO_SOURCE_DIR;
    if (!config::load_setup(root + "/configs/korebot.toml", "", out.robot, err))
      throw std::runtime_error(err.to_string());
    out.model = robot_model(out.robot.robot);
    Error lerr;
    if (!files::load_program_file(root + "/examples/reference-line-follower.kvp", out.reference, lerr))
      throw std::runtime_error(lerr.to_string());
    return out;
  }();
  return s;
}

struct Outcome {
  RunResult result;
  std::vector<TrajectoryPoint> path;
};

Outcome run_reference(std::uint64_t seed, int run, bool noise) {
  const Fixture& s = fixture();
  SimulationConfig c;
  c.record_trajectory = true;
  c.noise.enabled = noise;
  const Twin twin(s.robot.robot, WorldConfig{}, Stage::Gray, c);
  const Scenario sn = twin.scenario(seed, run);
  auto camera = twin.camera(sn.world);
  Simulation sim = twin.new_simulation(sn, *camera);
  auto interp = std::make_unique<Interpreter>(s.robot.profile);
  const RunResult r = run_program(sim, s.reference, *interp);
  return {r, sim.trajectory()};
}

bool identical(const Outcome& a, const Outcome& b) {
  if (a.path.size() != b.path.size() || a.result.visited != b.result.visited) return false;
  for (std::size_t i = 0; i < a.path.size(); ++i) {  // bit for bit: == on doubles, no tolerance
    const TrajectoryPoint &p = a.path[i], &q = b.path[i];
    if (p.t != q.t || p.x != q.x || p.y != q.y || p.heading != q.heading || p.left_mps != q.left_mps ||
        p.right_mps != q.right_mps || p.segment != q.segment || p.distance != q.distance)
      return false;
  }
  return a.result.fitness == b.result.fitness && a.result.frames_used == b.result.frames_used;
}

TEST(Runs, SameProgramAndSeedGiveBitIdenticalRuns) {
  const Outcome a = run_reference(11, 0, true), b = run_reference(11, 0, true);
  ASSERT_GT(a.path.size(), 1000u);
  EXPECT_TRUE(identical(a, b));
  EXPECT_FALSE(identical(a, run_reference(12, 0, true)));  // and the seed matters
}

// The unread-frames lever (Simulation::draw_frames): a program that never
// reads IMAGE runs the same without its frames drawn; one that reads it does
// not (so the lever really skips the drawing), and reads_image tells them apart.
TEST(Runs, FramesNeedNotBeDrawnForAProgramThatNeverReadsThem) {
  const Fixture& s = fixture();
  SimulationConfig c;
  c.record_trajectory = true;
  c.noise.enabled = true;
  const Twin twin(s.robot.robot, WorldConfig{}, Stage::BlackFog, c);
  const Scenario sn = twin.scenario(5, 1);
  auto camera = twin.camera(sn.world);
  auto interp = std::make_unique<Interpreter>(s.robot.profile);
  auto run = [&](const Program& p, bool draw) {
    Simulation sim = twin.new_simulation(sn, *camera);
    sim.draw_frames(draw);
    const RunResult r = run_program(sim, p, *interp);
    return Outcome{r, sim.trajectory()};
  };
  Program blind;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT (MUL 0.4 (SUB 0.3 0.5)) (ADD 0.1 0.15))", blind, err)) << err.to_string();
  ASSERT_FALSE(reads_image(blind));
  ASSERT_TRUE(reads_image(s.reference));
  const Outcome drawn = run(blind, true), undrawn = run(blind, false);
  EXPECT_EQ(drawn.result.fitness, undrawn.result.fitness);
  EXPECT_EQ(drawn.result.frames_used, undrawn.result.frames_used);
  ASSERT_EQ(drawn.path.size(), undrawn.path.size());
  for (std::size_t k = 0; k < drawn.path.size(); ++k) {
    ASSERT_EQ(drawn.path[k].x, undrawn.path[k].x) << k;
    ASSERT_EQ(drawn.path[k].y, undrawn.path[k].y) << k;
  }
  const Outcome seeing = run(s.reference, true), blindfolded = run(s.reference, false);
  EXPECT_NE(seeing.path.back().x, blindfolded.path.back().x) << "the reference saw no frames and still drove the same";
}

TEST(Runs, ThreadsGiveTheSameRunsAsOneThread) {
  std::vector<Outcome> serial, parallel(4);
  for (int k = 0; k < 4; ++k) serial.push_back(run_reference(5, k, true));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) threads.emplace_back([k, &parallel] { parallel[k] = run_reference(5, k, true); });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(identical(serial[k], parallel[k])) << "run " << k;
}

// An assessment of the paper scenario without the transfer column (the
// tests' own seeds, lines and probe).
AssessmentConfig paper_assessment(std::uint64_t seed, int lines, int probe_lines) {
  AssessmentConfig c;
  c.seed = seed;
  c.lines = lines;
  c.scenarios = {ScenarioKind::Paper};
  c.transfer = false;
  c.probe_lines = probe_lines;
  return c;
}

TEST(Runs, ReferenceControllerReachesEightyPercentOfTheOracleInEveryStage) {
  const Fixture& s = fixture();
  const AssessmentConfig c = paper_assessment(3, 12, 3);  // held out: the reference was tuned on assessment seed 900
  const Assessment a = assess(s.reference, s.robot.profile, Twin(s.robot.robot, WorldConfig{}), c);
  std::printf("%s", format_assessment(a, c).c_str());
  ASSERT_EQ(a.stages.size(), 3u);
  for (const StageResult& r : a.stages) {
    // The line begins at the robot, and is longer than a 20 s run covers:
    // the oracle visits most of it, not all (docs/simulation.md).
    EXPECT_GT(r.oracle, 0.8) << stage_name(r.stage);
    EXPECT_LT(r.oracle, 0.95) << stage_name(r.stage);
    EXPECT_GE(r.share(), 0.8) << stage_name(r.stage);
    EXPECT_GE(r.noisy_share(), 0.7) << stage_name(r.stage);        // it does not lean on clean images
    EXPECT_NE(r.noisy_fitness, r.fitness) << stage_name(r.stage);  // the noisy runs are runs of their own
  }
  EXPECT_TRUE(a.omega_responds);
  EXPECT_GT(a.omega_response, 1.0);
}

TEST(Runs, PaperLinesOutlastARunAndGoingStraightIsFlagged) {
  const Fixture& s = fixture();
  Program straight, blind;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT 0 0.3)", straight, err));
  ASSERT_TRUE(parse_expression("(ROOT (MUL 0 (CoGH IMAGE)) (ADD 0.2 (MUL 0.1 (CoGH IMAGE))))", blind, err));
  AssessmentConfig c = paper_assessment(4, 30, 3);
  const Assessment a = assess(straight, s.robot.profile, Twin(s.robot.robot, WorldConfig{}), c);
  // The paper scenario's lines are calibrated to the paper's: a 20 s run
  // at top speed along the line visits 0.80-0.92 of it, and going straight
  // visits its first stretch (figure 7's "wrong behavior" scored 0.40; on
  // these longer lines it scores 0.12-0.18, docs/simulation.md).
  EXPECT_GE(a.stages[0].oracle, 0.80);
  EXPECT_LE(a.stages[0].oracle, 0.92);
  EXPECT_GE(a.stages[0].fitness, 0.10);
  EXPECT_LE(a.stages[0].fitness, 0.45);
  EXPECT_FALSE(a.omega_responds);
  EXPECT_EQ(a.omega_response, 0.0);
  c.lines = 2;
  // A program that reads the image but never steers by it is flagged too.
  EXPECT_FALSE(assess(blind, s.robot.profile, Twin(s.robot.robot, WorldConfig{}), c).omega_responds);
}

// A program that drives only when most 3x3 windows vary (THRESH of STDV):
// on a clean image the flat floor does not, under the camera noise of the
// envelope it does. The noisy column shows what the clean one cannot.
TEST(Runs, TheNoisyColumnShowsAProgramThatLeansOnCameraNoise) {
  const Fixture& s = fixture();
  Program leaning;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT 0 (IfThenElse (MMEAN (THRESH (STDV IMAGE 0.9) 1.5)) 120 0 0.3))", leaning, err))
      << err.message;
  const AssessmentConfig cfg = paper_assessment(6, 3, 1);
  const Assessment a = assess(leaning, s.robot.profile, Twin(s.robot.robot, WorldConfig{}), cfg);
  ASSERT_EQ(a.stages.size(), 3u);
  for (const StageResult& r : a.stages) {
    EXPECT_LT(r.share(), 0.05) << stage_name(r.stage);       // it stands still
    EXPECT_GT(r.noisy_share(), 0.1) << stage_name(r.stage);  // it drives (straight)
  }
}

// A follower that steers only once the line's centre of gravity is past 0.85
// of the half-width (it switches between branches, as evolved programs do):
// 4 cm beside the line it does not turn, further off it does.
TEST(Runs, TheProbeFindsAFollowerThatSteersOnlyWhenTheLineIsFarOffCentre) {
  const Fixture& s = fixture();
  const std::string c = "(CoGH (THRESH (SUB 255 (EXTRACT IMAGE 0 1 1 0.5)) 160))";
  Program gated;
  Error err;
  ASSERT_TRUE(
      parse_expression("(ROOT (IfThenElse " + c + " -0.85 2 (IfThenElse 0.85 " + c + " -2 0)) 0.2)", gated, err))
      << err.message;
  AssessmentConfig cfg = paper_assessment(4, 1, 3);
  cfg.seconds = 0.1;
  const Twin twin(s.robot.robot, WorldConfig{});
  const Assessment a = assess(gated, s.robot.profile, twin, cfg);
  EXPECT_TRUE(a.omega_responds) << a.omega_response;
  EXPECT_GT(a.omega_response_offset_m, 0.04);
  cfg.probe_offsets_m = {0.04};  // the probe before it took several offsets
  const Assessment near = assess(gated, s.robot.profile, twin, cfg);
  EXPECT_FALSE(near.omega_responds) << near.omega_response;
  EXPECT_LT(near.omega_response, a.omega_response);
}

// The probe renders its views once; each program's answer is then what a
// probe of its own gives, whatever was probed before it (a pick probes
// candidates one after another).
TEST(Runs, OneProbeAnswersEveryProgramAsAProbeOfItsOwn) {
  const Fixture& s = fixture();
  Program straight, stateful;
  Error err;
  ASSERT_TRUE(parse_expression("(ROOT 0 0.3)", straight, err));
  ASSERT_TRUE(parse_expression("(ROOT (ADD (READ 0) (MUL 0.01 (CoGH IMAGE))) (WRITE 0 (CoGH IMAGE)))", stateful, err))
      << err.message;
  const AssessmentConfig cfg = paper_assessment(4, 1, 2);
  const Twin twin(s.robot.robot, WorldConfig{});
  const std::uint64_t lines = domain_seed(LineDomain::Validation, 11);
  const OmegaProbe shared(twin, lines, cfg);
  const Program* programs[] = {&s.reference, &straight, &stateful, &s.reference};
  for (const Program* p : programs) {
    const OmegaResponse once = shared.response(*p, s.robot.profile);
    const OmegaResponse own = OmegaProbe(twin, lines, cfg).response(*p, s.robot.profile);
    EXPECT_EQ(once.response, own.response);
    EXPECT_EQ(once.offset_m, own.offset_m);
    EXPECT_EQ(once.responds, own.responds);
  }
  EXPECT_TRUE(shared.response(s.reference, s.robot.profile).responds);
  EXPECT_FALSE(shared.response(straight, s.robot.profile).responds);
  EXPECT_EQ(shared.response(straight, s.robot.profile).response, 0.0);
}

TEST(Runs, ASimulatedStepAllocatesNothing) {
  const Fixture& s = fixture();
  SimulationConfig c;
  c.noise.enabled = true;  // the noisy paths too
  const Twin twin(s.robot.robot, WorldConfig{}, Stage::Gray, c);
  const Scenario sn = twin.scenario(3, 0);
  auto camera = twin.camera(sn.world);
  Simulation sim = twin.new_simulation(sn, *camera);
  auto interp = std::make_unique<Interpreter>(s.robot.profile);
  hal::SimulatedCameraTiming timing;
  hal::SimulatedBoard board(sim, timing);
  controller::ControllerConfig cc;
  cc.limits = twin.robot().limits;
  controller::LocalEvaluator local(*interp);
  controller::Controller loop(board.board(), local, cc);
  loop.step(s.reference);
  const long before = test::allocations();
  for (int k = 0; k < 300; ++k) ASSERT_EQ(loop.step(s.reference).status, controller::StepStatus::Ok);
  EXPECT_EQ(test::allocations() - before, 0);
  EXPECT_GT(sim.result().steps, 1000u);  // ten seconds of physics happened
}

}  // namespace
}  // namespace korevo::desktop
