// The evolution configuration: configs/paper.toml is Table 1, the stages
// switch where the paper says, and bad configurations are refused with the
// key named.
#include <gtest/gtest.h>

#include "korevo/evolve/evolution_config.hpp"

namespace korevo::evolve {
namespace {

const std::string kHeader = "format = \"korevo-evolution 1\"\n";

std::string refusal(const std::string& text) {
  EvolutionConfig c;
  Error err;
  EXPECT_FALSE(parse_evolution_config(text, "t.toml", c, err)) << text;
  return err.to_string();
}

TEST(EvolutionConfig, PaperConfigurationIsTableOne) {
  EvolutionConfig c;
  Error err;
  ASSERT_TRUE(load_evolution_config(std::string(KOREVO_SOURCE_DIR "/configs/paper.toml"), c, err)) << err.to_string();
  EXPECT_EQ(c.population, 100);
  EXPECT_EQ(c.generations, 50);
  EXPECT_EQ(c.children(), 600);  // oversize ratio 7, parents counted
  EXPECT_DOUBLE_EQ(c.breeding.crossover, 0.9);
  EXPECT_DOUBLE_EQ(c.breeding.standard_mutation, 0.05);
  EXPECT_DOUBLE_EQ(c.breeding.shrink_mutation, 0.05);
  EXPECT_DOUBLE_EQ(c.breeding.swap_mutation, 0.05);
  EXPECT_EQ(c.runs, 3);
  EXPECT_DOUBLE_EQ(c.simulation.seconds, 20.0);
  EXPECT_EQ(c.generator.min_depth, 2);
  EXPECT_EQ(c.generator.max_depth, 5);
  EXPECT_EQ(c.breeding.operators.max_depth, 17);
  EXPECT_EQ(c.robot, std::string(KOREVO_SOURCE_DIR "/configs/korebot.toml"));  // relative to the project
  // The defaults are the same setup: an empty file is the paper too.
  EvolutionConfig d;
  ASSERT_TRUE(parse_evolution_config(kHeader, "empty.toml", d, err)) << err.to_string();
  EXPECT_EQ(d.children(), c.children());
  EXPECT_EQ(d.black_background_from, c.black_background_from);
}

TEST(EvolutionConfig, StagesSwitchAtFifteenAndThirty) {
  const EvolutionConfig c;
  const desktop::WorldConfig w;
  EXPECT_STREQ(desktop::stage_name(stage_of(c, 0)), "gray");
  EXPECT_STREQ(desktop::stage_name(stage_of(c, 14)), "gray");
  EXPECT_STREQ(desktop::stage_name(stage_of(c, 15)), "black");
  EXPECT_STREQ(desktop::stage_name(stage_of(c, 29)), "black");
  EXPECT_STREQ(desktop::stage_name(stage_of(c, 30)), "black+fog");
  EXPECT_EQ(run_twin(c, {}, 14, 0).view().background_gray, w.background_gray_medium);
  EXPECT_EQ(run_twin(c, {}, 15, 0).view().background_gray, w.background_gray_black);
  EXPECT_FALSE(run_twin(c, {}, 29, 0).view().fog);
  EXPECT_TRUE(run_twin(c, {}, 30, 0).view().fog);
  EXPECT_EQ(run_twin(c, {}, 30, 0).view().fog_end_m, w.fog_end_m);
}

TEST(EvolutionConfig, KeepingTheEarlierStagesSpreadsTheRunsOverEveryStageMetNewestFirst) {
  EvolutionConfig c;
  c.black_background_from = 3;
  c.fog_from = 6;
  for (int run = 0; run < 6; ++run) EXPECT_EQ(run_stage(c, 7, run), desktop::Stage::BlackFog) << "off: the paper's";
  c.keep_earlier = true;
  const desktop::Stage fog = desktop::Stage::BlackFog, black = desktop::Stage::Black, gray = desktop::Stage::Gray;
  const desktop::Stage at7[] = {fog, black, gray, fog, black, gray};
  for (int run = 0; run < 6; ++run) EXPECT_EQ(run_stage(c, 7, run), at7[run]) << "run " << run;
  EXPECT_EQ(run_stage(c, 4, 0), black);
  EXPECT_EQ(run_stage(c, 4, 1), gray);
  EXPECT_EQ(run_stage(c, 4, 2), black);
  for (int run = 0; run < 3; ++run) EXPECT_EQ(run_stage(c, 2, run), gray);
  EXPECT_FALSE(run_twin(c, {}, 7, 2).view().fog);
  EXPECT_TRUE(run_twin(c, {}, 7, 3).view().fog);
  // A stage no generation was in alone is not met: fog with the black background at once.
  c.fog_from = 3;
  EXPECT_EQ(run_stage(c, 5, 1), gray);
  EXPECT_EQ(run_stage(c, 5, 2), fog);
  c.black_background_from = c.fog_from = 0;
  EXPECT_EQ(run_stage(c, 0, 1), fog);
  // The newest stage weighted: twice in each cycle of four.
  c.black_background_from = 3;
  c.fog_from = 6;
  c.newest_weight = 2;
  const desktop::Stage weighted[] = {fog, fog, black, gray, fog, fog};
  for (int run = 0; run < 6; ++run) EXPECT_EQ(run_stage(c, 7, run), weighted[run]) << "run " << run;
  EXPECT_EQ(run_stage(c, 4, 2), gray);
  EXPECT_EQ(run_stage(c, 4, 3), black);
  // The key is read.
  EvolutionConfig d;
  Error err;
  ASSERT_TRUE(parse_evolution_config(std::string(kHeader) + "[stages]\nkeep_earlier = true\nnewest_weight = 3\n",
                                     "s.toml", d, err))
      << err.to_string();
  EXPECT_TRUE(d.keep_earlier);
  EXPECT_EQ(d.newest_weight, 3);
  EXPECT_FALSE(parse_evolution_config(std::string(kHeader) + "[stages]\nnewest_weight = 0\n", "s.toml", d, err));
  EXPECT_NE(err.to_string().find("newest_weight"), std::string::npos) << err.to_string();
}

TEST(EvolutionConfig, TheCameraNoiseSpreadIsReadAndBounded) {
  EvolutionConfig d;
  Error err;
  ASSERT_TRUE(parse_evolution_config(std::string(kHeader) + "[noise]\nenabled = true\ncamera_sd_run_spread = 1.0\n",
                                     "n.toml", d, err))
      << err.to_string();
  EXPECT_EQ(d.simulation.noise.camera_sd_run_spread, 1.0);
  EXPECT_EQ(EvolutionConfig{}.simulation.noise.camera_sd_run_spread, 0.0);  // off: runs as before
  EXPECT_FALSE(
      parse_evolution_config(std::string(kHeader) + "[noise]\ncamera_sd_run_spread = 1.5\n", "n.toml", d, err));
  EXPECT_NE(err.to_string().find("noise.camera_sd_run_spread"), std::string::npos) << err.to_string();
}

TEST(EvolutionConfig, ChildrenCountIsAParameter) {
  EvolutionConfig c;
  Error err;
  ASSERT_TRUE(parse_evolution_config(kHeader + "[evolution]\nratio_counts_parents = false\n", "t.toml", c, err));
  EXPECT_EQ(c.children(), 700);  // 7N, Open BEAGLE before 3.0.2
}

TEST(EvolutionConfig, SizePressuresAreReadAndOffByDefault) {
  EvolutionConfig c, d;
  Error err;
  EXPECT_FALSE(c.breeding.lexicase_parsimony);
  EXPECT_EQ(c.breeding.size_tournament, 1.0);
  ASSERT_TRUE(parse_evolution_config(kHeader + "[operators]\nlexicase_parsimony = true\nsize_tournament = 1.4\n",
                                     "p.toml", d, err))
      << err.to_string();
  EXPECT_TRUE(d.breeding.lexicase_parsimony);
  EXPECT_EQ(d.breeding.size_tournament, 1.4);
}

TEST(EvolutionConfig, BadConfigurationsAreRefusedWithTheKeyNamed) {
  EXPECT_EQ(refusal(kHeader + "[evolution]\npopulaton = 100\n"), "t.toml:3:13: evolution.populaton: unknown key");
  EXPECT_EQ(refusal(kHeader + "[evolution]\npopulation = \"many\"\n"),
            "t.toml:3:14: evolution.population: expected an integer");
  EXPECT_NE(refusal(kHeader + "[operators]\ncrossover = -1.0\n").find("operators: weights"), std::string::npos);
  EXPECT_NE(refusal(kHeader + "[evaluation]\ncamera = \"fisheye\"\n").find("evaluation.camera"), std::string::npos);
  EXPECT_NE(refusal(kHeader + "[mutation]\nrate = 1\n").find("mutation: unknown key"), std::string::npos);
  EXPECT_NE(refusal("format = \"korevo-robot 1\"\n").find("expected 'korevo-evolution 1'"), std::string::npos);
  EXPECT_NE(refusal(kHeader + "[evolution\n").find("t.toml:2"), std::string::npos);  // a TOML syntax error
  EXPECT_NE(
      refusal(kHeader + "[operators]\nsize_tournament = 2.5\n").find("operators.size_tournament: must be in [1, 2]"),
      std::string::npos);
  EXPECT_NE(refusal(kHeader + "[operators]\nsize_tournament = nan\n").find("operators.size_tournament"),
            std::string::npos);
}

// The held-out lines may be of another world than the training lines; left
// out, they are of the run's own.
TEST(EvolutionConfig, HeldOutLinesAreOfTheirOwnWorldOrTheRunsOwn) {
  EvolutionConfig c;
  Error err;
  const std::string src = KOREVO_SOURCE_DIR;
  ASSERT_TRUE(parse_evolution_config(kHeader + "[world]\nfile = \"" + src + "/configs/worlds/short-lines.toml\"\n",
                                     "t.toml", c, err))
      << err.to_string();
  EXPECT_EQ(desktop::world_hash(c.held_out_world), desktop::world_hash(c.world));
  EXPECT_EQ(c.world.line_walk_control_points, 7);
  ASSERT_TRUE(parse_evolution_config(kHeader + "[world]\nfile = \"" + src +
                                         "/configs/worlds/short-lines.toml\"\nheld_out_file = \"" + src +
                                         "/configs/worlds/paper.toml\"\n",
                                     "t.toml", c, err))
      << err.to_string();
  EXPECT_EQ(desktop::world_hash(c.held_out_world), desktop::world_hash(desktop::WorldConfig{}));
  EXPECT_NE(desktop::world_hash(c.held_out_world), desktop::world_hash(c.world));
  EXPECT_NE(refusal(kHeader + "[world]\nheld_out_file = \"no-such-world.toml\"\n").find("world.held_out_file: "),
            std::string::npos);
}

TEST(EvolutionConfig, ALinePoolHoldsTheRunsAndIsNotForLexicase) {
  EvolutionConfig c;
  Error err;
  ASSERT_TRUE(parse_evolution_config(kHeader + "[evaluation]\nruns = 3\nline_pool = 30\n", "t.toml", c, err))
      << err.to_string();
  EXPECT_EQ(c.line_pool, 30);
  EXPECT_NE(refusal(kHeader + "[evaluation]\nruns = 3\nline_pool = 2\n")
                .find("evaluation.line_pool: must be 0 or in [runs, 1000] (it is 2, runs 3)"),
            std::string::npos);
  EXPECT_NE(refusal(kHeader + "[evolution]\nsurvival = \"lexicase\"\n[evaluation]\nline_pool = 30\n")
                .find("evaluation.line_pool: lexicase's cases are the runs"),
            std::string::npos);
}

// The scenario curriculum: before search_from every run in the world's
// scenario; from it, the last search_share of the runs in the search
// scenario, and their twins' worlds say so.
TEST(EvolutionConfig, SearchRunsBeginAtTheirGenerationForTheirShareOfTheRuns) {
  EvolutionConfig c;
  Error err;
  ASSERT_TRUE(parse_evolution_config(
      kHeader + "[evaluation]\nruns = 6\n[stages]\nsearch_from = 4\nsearch_share = 0.5\n", "t.toml", c, err))
      << err.to_string();
  const config::RobotDescription robot;
  for (int g : {0, 3, 4, 9})
    for (int run = 0; run < 6; ++run) {
      const bool search = g >= 4 && run >= 3;
      EXPECT_EQ(run_scenario(c, g, run), search ? desktop::ScenarioKind::Search : desktop::ScenarioKind::Paper)
          << g << " " << run;
      EXPECT_EQ(run_twin(c, robot, g, run).world().scenario, run_scenario(c, g, run));
    }
  // The default: never; a share rounds to at least one run.
  EvolutionConfig d;
  ASSERT_TRUE(parse_evolution_config(kHeader, "t.toml", d, err));
  EXPECT_EQ(run_scenario(d, 100, 2), desktop::ScenarioKind::Paper);
  ASSERT_TRUE(parse_evolution_config(
      kHeader + "[evaluation]\nruns = 3\n[stages]\nsearch_from = 0\nsearch_share = 0.01\n", "t.toml", c, err));
  EXPECT_EQ(run_scenario(c, 0, 1), desktop::ScenarioKind::Paper);
  EXPECT_EQ(run_scenario(c, 0, 2), desktop::ScenarioKind::Search);
  EXPECT_NE(
      refusal(kHeader + "[stages]\nsearch_share = 0.0\n").find("stages.search_share: must be in (0, 1] (it is 0)"),
      std::string::npos);
  EXPECT_NE(refusal(kHeader + "[stages]\nsearch_from = -2\n").find("stages.search_from: must be -1 (off)"),
            std::string::npos);
}

// What would make a run that cannot mean anything is refused, the message
// naming every bound and the values given.
TEST(EvolutionConfig, DegenerateRunsAreRefusedWithTheirValues) {
  EXPECT_NE(refusal(kHeader + "[fitness]\nvisited = 0.0\nnear = 0.0\ncollinearity = 0.0\n")
                .find("fitness: visited, near and collinearity are all 0: no run could score"),
            std::string::npos);
  EXPECT_NE(refusal(kHeader + "[initialisation]\ngain_min = 1e-300\n")
                .find("1/65536 <= gain_min <= gain_max <= 1000 is required (gain_min 1e-300, gain_max 30;"),
            std::string::npos);
  EXPECT_NE(refusal(kHeader + "[evaluation]\nseconds = 1e-300\n")
                .find("evaluation.seconds: must be in [0.1, 3600] (it is 1e-300"),
            std::string::npos);
  EXPECT_NE(refusal(kHeader + "[evaluation]\nhall_of_fame = -1\n")
                .find("evaluation.hall_of_fame: must be in [0, 1000] (it is -1)"),
            std::string::npos);
  EXPECT_NE(refusal(kHeader + "[evaluation]\nseconds = 200.0\nmax_seconds = 60.0\n")
                .find("seconds <= max_seconds <= 3600 are required (food_seconds_per_segment 0, seconds 200, "
                      "max_seconds 60)"),
            std::string::npos);
}

}  // namespace
}  // namespace korevo::evolve
