#include "evolve_output.hpp"

#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "korevo/files/file_write.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/desktop/assessment.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/top_view.hpp"
#include "plot.hpp"

namespace korevo::cli {

namespace fs = std::filesystem;

EvolveOutput::EvolveOutput(std::string dir, const evolve::EvolutionConfig& config, const evolve::CheckpointMeta& meta,
                           const config::RobotSetup& setup)
    : dir_(std::move(dir)), config_(config), meta_(meta), setup_(setup) {
  std::error_code ec;
  fs::create_directories(dir_ + "/best", ec);
  if (ec) throw CommandError(dir_ + "/best: " + ec.message());
}

void EvolveOutput::log_failure(int generation, const std::string& program, const std::string& reason) {
  // Appended, not replaced: the log of a long run grows line by line.
  const std::string path = dir_ + "/failures.log",
                    line = "generation " + std::to_string(generation) + ": " + reason + ": " + program + "\n";
  std::FILE* f = std::fopen(path.c_str(), "a");
  bool written = f && std::fwrite(line.data(), 1, line.size(), f) == line.size();
  if (f) written = std::fclose(f) == 0 && written;
  if (!written) std::fprintf(stderr, "korevo evolve: %s: cannot write a failure's line\n", path.c_str());
}

std::string EvolveOutput::program_file(const evolve::HallOfFameEntry& e, double validation) const {
  config::Provenance p;
  p.config = config::hash_hex(meta_.config_text);
  p.robot = meta_.robot_hash;
  p.profile = meta_.profile_hash;
  p.world = meta_.world_hash;
  p.seed = config_.seed;
  p.generation = e.generation;
  char fit[240];
  int at = std::snprintf(fit, sizeof fit, "fitness %.4f (visited %.4f), mean over %d runs of generation %d's lines",
                         e.fitness, e.visited, config_.runs, e.generation);
  if (validation >= 0)
    std::snprintf(fit + at, sizeof fit - static_cast<std::size_t>(at),
                  "; validation fitness %.4f on %d validation lines (picked among the best %d%s)", validation,
                  config_.validation_lines, config_.validation_candidates,
                  config_.hall_of_fame > 0 ? " and the hall of fame" : "");
  const std::string comments = "evolved by korevo " + meta_.korevo_version + " from " + meta_.config_name + ", " +
                               config_.robot + ", " + setup_.profile_path + "\n" + fit + "\n" +
                               config::format_provenance(p);
  return format_program(e.program, comments);
}

void EvolveOutput::write_generation(const evolve::EvolutionState& s) {
  Error err;
  char name[64];
  std::snprintf(name, sizeof name, "/best/gen-%03d.kvp", s.generation);
  const auto best = static_cast<std::size_t>(evolve::best_of_population(config_, s, 1).front());
  if (!files::write_file(
          dir_ + name,
          program_file(evolve::HallOfFameEntry{s.population[best], s.generation, s.fitness[best], s.visited[best]}),
          err))
    throw CommandError(err.to_string());
  std::string csv =
      "generation,stage,best,mean,sd,best_visited,mean_depth,max_depth,mean_size,max_size,evaluations,failures,"
      "wall_s,children_mean\n";
  for (const evolve::GenerationStats& g : s.stats) {
    // Sized by a first pass, so that no row is ever cut.
    // children_mean is empty for generations of a checkpoint that had none.
    char children[32] = "";
    if (g.children_mean >= 0) std::snprintf(children, sizeof children, "%.6f", g.children_mean);
    auto row = [&](char* out, std::size_t n) {
      return std::snprintf(out, n, "%d,%s,%.6f,%.6f,%.6f,%.6f,%.3f,%d,%.3f,%d,%ld,%d,%.3f,%s\n", g.generation,
                           g.stage.c_str(), g.best, g.mean, g.sd, g.best_visited, g.mean_depth, g.max_depth,
                           g.mean_size, g.max_size, g.evaluations, g.failures, g.wall_s, children);
    };
    std::string line(static_cast<std::size_t>(row(nullptr, 0)) + 1, '\0');
    line.resize(static_cast<std::size_t>(row(line.data(), line.size())));
    csv += line;
  }
  if (!files::write_file(dir_ + "/stats.csv", csv, err)) throw CommandError(err.to_string());
}

void EvolveOutput::write_validation(const evolve::EvolutionState& s,
                                    const std::vector<evolve::Evolver::ValidationCandidate>& candidates) {
  std::string csv = "rank,individual,validation,gray,black,black+fog,training_fitness,probe,generation\n";
  auto share = [](double v) {
    char b[32] = "";
    if (v >= 0) std::snprintf(b, sizeof b, "%.6f", v);
    return std::string(b);
  };
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const evolve::Evolver::ValidationCandidate& c = candidates[k];
    const char* probe = c.probe > 0 ? "follows" : c.probe < 0 ? "ignores" : "";
    const evolve::HallOfFameEntry e = evolve::Evolver::candidate(s, c);
    // A hall of fame's entry has no slot in the last generation.
    csv += std::to_string(k + 1) + "," + (c.individual >= 0 ? std::to_string(c.individual) : std::string()) + "," +
           share(c.mean) + "," + share(c.stage[0]) + "," + share(c.stage[1]) + "," + share(c.stage[2]) + "," +
           share(e.fitness) + "," + probe + "," + std::to_string(e.generation) + "\n";
  }
  Error err;
  if (!files::write_file(dir_ + "/validation.csv", csv, err)) throw CommandError(err.to_string());
}

void EvolveOutput::write_final(const evolve::EvolutionState& s, const evolve::Evolver::ValidationCandidate& best,
                               double validation, int assess_lines) {
  const bool assess = assess_lines > 0;
  Error err;
  const evolve::HallOfFameEntry chosen = evolve::Evolver::candidate(s, best);
  const Program& best_program = chosen.program;
  if (!files::write_file(dir_ + "/best.kvp", program_file(chosen, validation), err))
    throw CommandError(err.to_string());
  if (validation >= 0 && best.individual >= 0)
    std::printf("the run's best: individual %d of the last generation, validation fitness %.3f on %d lines\n",
                best.individual, validation, config_.validation_lines);
  else if (validation >= 0)
    std::printf(
        "the run's best: a program of generation %d, from the hall of fame, validation fitness %.3f on %d lines\n",
        chosen.generation, validation, config_.validation_lines);
  // Figure 5: fitness, depth and size against generation, by gnuplot.
  {
    const std::string g =
        "# Plots of stats.csv (korevo evolve); run again with: gnuplot plots.gp\n" + plot_preamble("evolution.png") +
        "set datafile separator ','\nset terminal pngcairo size 900,1000 font ',10'\n"
        "set output outfile\nset multiplot layout 3,1 title 'korevo evolve: " +
        meta_.config_name + ", seed " + std::to_string(config_.seed) +
        "'\nset key left top\nset grid\nset xlabel 'generation'\n"
        "set ylabel 'fitness'\nset yrange [0:1]\n"
        "plot 'stats.csv' every ::1 using 1:3 with lines lw 2 title 'best', "
        "'' every ::1 using 1:4 with lines lw 2 title 'mean', "
        "'' every ::1 using 1:14 with lines lw 1 dt 2 title 'children mean (before survival)', "
        "'' every ::1 using 1:($4-$5):($4+$5) with filledcurves fs transparent solid 0.2 noborder title 'mean +- sd'\n"
        "set autoscale y\nset ylabel 'tree depth'\n"
        "plot 'stats.csv' every ::1 using 1:7 with lines lw 2 title 'mean', '' every ::1 using 1:8 with lines lw 2 "
        "title 'max'\n"
        "set ylabel 'tree size (nodes)'\n"
        "plot 'stats.csv' every ::1 using 1:9 with lines lw 2 title 'mean', '' every ::1 using 1:10 with lines lw 2 "
        "title 'max'\nunset multiplot\n";
    if (std::string output; !plot_with_gnuplot(dir_, "plots.gp", g, "evolution.png", output))
      std::fprintf(stderr, "korevo evolve: no plots (%s/evolution.png): %s\n", dir_.c_str(), output.c_str());
  }
  // Figure 6: the best individual on three lines it never met.
  fs::create_directories(dir_ + "/paths");
  auto interpreter = std::make_unique<Interpreter>(setup_.profile);
  const desktop::Twin last = evolve::held_out_twin(config_, setup_.robot, evolve::run_stage(config_, s.generation, 0));
  desktop::SimulationConfig with_path = config_.simulation;
  with_path.record_trajectory = true;
  const desktop::Twin twin = last.with_simulation(with_path);
  std::printf("the best individual on unseen lines:");
  for (int k = 0; k < 3; ++k) {
    const desktop::Scenario sn = twin.scenario(
        desktop::domain_seed(desktop::LineDomain::Validation, Rng::derive(config_.seed, 0x0A5EE9).next()), k);
    auto camera = twin.camera(sn.world);
    desktop::Simulation sim = twin.new_simulation(sn, *camera);
    const desktop::RunResult r = desktop::run_program(sim, best_program, *interpreter);
    std::printf(" %.3f", r.fitness);
    if (!desktop::save_top_view(dir_ + "/paths/line-" + std::to_string(k + 1) + ".png", sn.world, sim.visited(),
                                sim.trajectory(), sn.start, 100, err))
      throw CommandError(err.to_string());
  }
  std::printf("\n");
  if (assess) {
    // Held-out lines in every stage of both scenarios: what a user gets.
    desktop::AssessmentConfig ac;
    ac.transfer = false;
    ac.lines = assess_lines;
    const desktop::Assessment a = desktop::assess(best_program, setup_.profile, last, ac);
    const std::string text = "program best.kvp, world " + desktop::world_hash(config_.held_out_world) + "\n" +
                             desktop::format_assessment(a, ac);
    std::fputs(text.c_str(), stdout);
    if (!files::write_file(dir_ + "/assessment.txt", text, err)) throw CommandError(err.to_string());
  }
  std::printf("wrote %s: stats.csv, best.kvp, best/gen-NNN.kvp, evolution.png, paths/line-K.png, %s%scheckpoint.json\n",
              dir_.c_str(), validation >= 0 ? "validation.csv, " : "", assess ? "assessment.txt, " : "");
}

}  // namespace korevo::cli
