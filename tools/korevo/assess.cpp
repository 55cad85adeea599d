// korevo assess: a program's share of the oracle on lines evolution never
// draws, in every stage of each scenario, with a transfer column and the
// behavioural probe of whether omega answers the line.
#include <cstdio>
#include <memory>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/desktop/assessment.hpp"
#include "korevo/desktop/simulation.hpp"

namespace korevo::cli {

void add_assess_command(CLI::App& app) {
  struct Options {
    std::string program, world, scenario = "both", config = config::kDefaultRobotPath, profile, out;
    desktop::AssessmentConfig assessment;
    bool no_transfer = false;
  };
  auto o = std::make_shared<Options>();
  desktop::AssessmentConfig& a = o->assessment;
  CLI::App* cmd = app.add_subcommand(
      "assess",
      "Assess a program on held-out lines (a seed domain evolution never draws from): its share of the "
      "oracle in every stage (gray, black, black + fog) of each scenario, a transfer column (noise, "
      "OSMesa, slower wheels, a later frame) and whether omega responds to the line");
  cmd->add_option("program", o->program, "program file (.kvp)")->required();
  cmd->add_option("--lines", a.lines, "lines per scenario, each met in every stage")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--seed", a.seed, "seed of the assessment lines")->capture_default_str();
  cmd->add_option("--probe-lines", a.probe_lines,
                  "lines of the behavioural probe (whether omega responds to the line); fewer: a quicker, "
                  "rougher answer")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seconds", a.seconds, "test time of a run")->check(CLI::Range(0.1, 3600.0))->capture_default_str();
  cmd->add_option("--world", o->world,
                  "world file (configs/worlds/*.toml; default: the built-in paper world); its "
                  "scenario is replaced by --scenario");
  cmd->add_option("--scenario", o->scenario, "paper, search or both")
      ->check(CLI::IsMember({"paper", "search", "both"}))
      ->capture_default_str();
  cmd->add_flag("--no-transfer", o->no_transfer, "leave out the transfer column (it renders with OSMesa: slower)");
  cmd->add_option("--threads", a.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024))->capture_default_str();
  cmd->add_option("--config", o->config, "robot description")->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile (default: the robot description's)");
  cmd->add_option("--out", o->out, "also write the table to this file");
  cmd->callback([o] {
    const config::RobotSetup setup = load_setup_or_throw(o->config, o->profile);
    WorldOptions world_options;
    world_options.file = o->world;
    const desktop::Twin twin = world_options.twin(setup.robot);
    const desktop::WorldConfig& world = twin.world();
    Program program;
    load_program_or_throw(o->program, program);
    warn_world_provenance(o->program, world);
    desktop::AssessmentConfig c = o->assessment;
    c.transfer = !o->no_transfer;
    if (o->scenario == "paper")
      c.scenarios = {desktop::ScenarioKind::Paper};
    else if (o->scenario == "search")
      c.scenarios = {desktop::ScenarioKind::Search};
    ProgressLine progress("assess", "lines");
    c.progress = [&progress](int done, int total) { progress.update(done, total); };
    const desktop::Assessment r = desktop::assess(program, setup.profile, twin, c);
    progress.finish();
    c.progress = nullptr;
    const std::string text =
        "program " + o->program + ", world " + desktop::world_hash(world) + "\n" + desktop::format_assessment(r, c);
    std::fputs(text.c_str(), stdout);
    if (!o->out.empty()) write_file_or_throw(o->out, text);
  });
}

}  // namespace korevo::cli
