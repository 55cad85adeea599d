// korevo evolve: the project's main job. Evolves line-following controllers
// in the simulation with the seed paper's setup (configs/paper.toml), on all
// cores or on a cluster through MPI, with a checkpoint after every
// generation; writes statistics, plots and programs the robot loads as they
// are (docs/evolution.md).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "command_support.hpp"
#include "commands.hpp"
#include "evolve_output.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/files/file_write.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/core/text_excerpt.hpp"
#include "korevo/desktop/assessment.hpp"
#include "korevo/evolve/checkpoint.hpp"
#include "korevo/evolve/evolver.hpp"
#include "korevo/evolve/mpi_evaluator.hpp"

namespace korevo::cli {
namespace {

namespace fs = std::filesystem;

// The random stream of the lines the run's best is probed on.
constexpr std::uint64_t kProbeStream = 0x9B0BE;

// A progress bar on a terminal, a plain log line otherwise. The time left
// comes from the recent generations (evolve::seconds_left).
void progress(const evolve::EvolutionState& s, const evolve::EvolutionConfig& c, long distinct, int assess_lines) {
  const evolve::GenerationStats& g = s.stats.back();
  const double left = evolve::seconds_left(s.stats, c.generations) + evolve::final_seconds(g, c, assess_lines);
  if (isatty(STDOUT_FILENO)) {
    const int width = 24, filled = c.generations > 0 ? width * s.generation / c.generations : width;
    std::printf("\rgeneration %d/%d [%s%s] %ld evaluations, best %.3f, mean %.3f, %s, %s left   ", s.generation,
                c.generations, std::string(static_cast<std::size_t>(filled), '#').c_str(),
                std::string(static_cast<std::size_t>(width - filled), '.').c_str(), s.evaluations, g.best, g.mean,
                g.stage.c_str(), duration_text(left).c_str());
    if (s.generation == c.generations) std::printf("\n");
  } else {
    std::printf(
        "generation %d/%d: best %.4f (visited %.4f), mean %.4f, sd %.4f, depth %.1f, size %.1f, %s, %ld "
        "evaluations (%ld distinct programs) in %.1f s, %s left\n",
        s.generation, c.generations, g.best, g.best_visited, g.mean, g.sd, g.mean_depth, g.mean_size, g.stage.c_str(),
        g.evaluations, distinct, g.wall_s, duration_text(left).c_str());
  }
  std::fflush(stdout);
}

// One run a folder: an exclusive lock on DIR/.lock for the life of the
// process (released by the kernel however the process ends). Taking it
// also proves the folder writable before a generation is computed.
void lock_run_folder(const std::string& dir) {
  const std::string path = dir + "/.lock";
  const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0) throw CommandError(path + ": " + std::strerror(errno) + " (the run's folder must be writable)");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    if (e == EWOULDBLOCK) throw CommandError(dir + " is in use by another korevo evolve: one run a folder");
    throw CommandError(path + ": " + std::strerror(e));
  }
}

// A run's identity: what makes its files its own (the configuration as
// read, the seed, the robot, profile and world). Kept in DIR/run-identity
// beside the checkpoint, so that a checkpoint copied in from another run is
// refused instead of mixing both runs' files.
constexpr const char* kRunIdentityFile = "run-identity";

std::string run_identity(const evolve::CheckpointMeta& m) {
  return config::hash_hex(m.config_text + "\nseed " + std::to_string(m.seed) + "\nrobot " + m.robot_hash +
                          "\nprofile " + m.profile_hash + "\nworld " + m.world_hash +
                          (m.held_out_world_hash.empty() ? "" : "\nheld-out world " + m.held_out_world_hash));
}

void check_run_identity(const std::string& dir, const evolve::CheckpointMeta& meta, bool resuming) {
  const std::string path = dir + "/" + kRunIdentityFile, id = run_identity(meta);
  std::string text;
  Error err;
  if (resuming && files::read_file_bounded(path, 4096, "a run identity", text, err)) {
    const std::string line = text.substr(0, text.find('\n'));
    if (line != "korevo-run " + id)
      throw CommandError("evolve --resume: " + dir + "/" + evolve::kCheckpointFile + " is not of the run whose files " +
                         "are in " + dir + " (" + path + " says '" + text_excerpt(line) +
                         "', the checkpoint's run is " + id + "): was it copied from another run?");
    return;
  }
  // A new run, or one from before run identities: this checkpoint's.
  if (!files::write_file(
          path, "korevo-run " + id + "\nconfig " + meta.config_name + "\nseed " + std::to_string(meta.seed) + "\n",
          err))
    throw CommandError(err.to_string());
}

}  // namespace

void add_evolve_command(CLI::App& app) {
  struct Options {
    std::string config = "configs/paper.toml", out = "evolve-out", resume, profile;
    int generations = -1, workers = 0;
    std::uint64_t seed = 0;
    bool seed_given = false, mpi = false, no_assess = false;
    int assess_lines = 30;
    evolve::EvaluationLevers levers;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "evolve",
      "Evolve line-following controllers in the simulation with the seed paper's setup; a checkpoint after "
      "every generation (--resume continues a run), statistics, plots and the best programs in --out");
  cmd->add_option("--config", o->config, "evolution configuration (TOML, docs/evolution.md)")->capture_default_str();
  cmd->add_option("--out", o->out,
                  "output folder: stats.csv, best.kvp, best/gen-NNN.kvp, plots, paths, "
                  "checkpoint.json")
      ->capture_default_str();
  cmd->add_option("--generations", o->generations,
                  "generations after generation 0 (default: the configuration's); "
                  "with --resume, extends the run (or ends it early, but never before "
                  "the generations done)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--seed", o->seed, "seed of every random stream (default: the configuration's)")
      ->each([o](const std::string&) { o->seed_given = true; });
  cmd->add_option("--workers", o->workers, "evaluation threads (0: all cores)")->capture_default_str();
  cmd->add_option("--shared-subtrees", o->levers.shared_subtrees,
                  "compute a program's repeated matrix operations and CoGH, CoGV, MMEAN subtrees once a frame (true or "
                  "false; the results are the "
                  "same either way, only the speed differs)")
      ->capture_default_str();
  cmd->add_option("--unread-frames", o->levers.unread_frames,
                  "skip drawing the camera's frames for programs that never read IMAGE (true or false; the same "
                  "results either way)")
      ->capture_default_str();
  cmd->add_option("--complete-runs-stop", o->levers.complete_runs_stop,
                  "end a run once every segment of its line is visited, when the fitness counts visited segments "
                  "alone (true or false; the same results either way)")
      ->capture_default_str();
  cmd->add_option("--profile", o->profile, "cost profile (default: the configuration's, else the robot's)");
  cmd->add_flag("--no-assess", o->no_assess,
                "skip the assessment of the run's best on held-out lines at the end "
                "(korevo assess, without the transfer column; about half a minute)");
  cmd->add_option("--assess-lines", o->assess_lines, "held-out lines a scenario for that assessment")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--resume", o->resume,
                  "continue the run whose checkpoint is in this folder (its configuration "
                  "is the one the run started with)");
  cmd->add_flag("--mpi", o->mpi,
                std::string("evaluate on MPI ranks: rank 0 breeds, the others evaluate (start with "
                            "mpirun -np K korevo evolve --mpi ...)") +
                    (evolve::kMpiAvailable ? "" : "; this build has no MPI"));
  cmd->callback([o] {
    evolve::MpiSession mpi(o->mpi);
    evolve::EvolutionConfig cfg;
    evolve::CheckpointMeta meta;
    evolve::EvolutionState state;
    Error cerr;
    Error err;
    const bool resuming = !o->resume.empty();
    std::string out = resuming ? o->resume : o->out;
    if (resuming) {
      if (!evolve::load_checkpoint(out + "/" + evolve::kCheckpointFile, state, meta, err))
        throw CommandError(err.to_string());
      if (!evolve::parse_evolution_config(meta.config_text, meta.config_name + " (as saved in the checkpoint)", cfg,
                                          cerr))
        throw CommandError(cerr.to_string());
      if (o->seed_given || !o->profile.empty())
        throw CommandError("evolve --resume: --seed and --profile are the run's own; they cannot change");
      cfg.seed = meta.seed;  // the command line's overrides when the run started
      cfg.profile = meta.profile;
      if (meta.generations >= 0) cfg.generations = meta.generations;  // and its length
    } else {
      meta.config_text = read_file_or_throw(o->config, config::kMaxConfigBytes, "a configuration");
      meta.config_name = o->config;
      if (!evolve::parse_evolution_config(meta.config_text, o->config, cfg, cerr)) throw CommandError(cerr.to_string());
      if (o->seed_given) cfg.seed = o->seed;
      if (!o->profile.empty()) cfg.profile = o->profile;
    }
    if (o->generations >= 0) cfg.generations = o->generations;
    if (resuming && cfg.generations < state.generation)
      throw CommandError("evolve --resume: " + out + " has " + std::to_string(state.generation) +
                         " generations done; --generations " + std::to_string(cfg.generations) +
                         " would end it before them (give " + std::to_string(state.generation) + " or more)");
    meta.generations = cfg.generations;
    config::RobotSetup setup;
    if (!config::load_setup(cfg.robot, cfg.profile, setup, cerr)) throw CommandError(cerr.to_string());
    std::string robot_hash, profile_hash;
    config::file_hash(cfg.robot, robot_hash);
    config::file_hash(setup.profile_path, profile_hash);
    if (resuming && (robot_hash != meta.robot_hash || profile_hash != meta.profile_hash))
      throw CommandError("evolve --resume: " + cfg.robot + " or " + setup.profile_path +
                         " changed since the run started (their hashes differ from the checkpoint's)");
    const std::string world_hash = desktop::world_hash(cfg.world);
    if (resuming && world_hash != meta.world_hash)
      throw CommandError("evolve --resume: the world (" + (cfg.world_file.empty() ? "built-in" : cfg.world_file) +
                         ", hash " + world_hash + ") is not the one the run started in (hash " + meta.world_hash + ")");
    meta.world_hash = world_hash;
    const std::string held_out_hash = cfg.held_out_world_file.empty() ? "" : desktop::world_hash(cfg.held_out_world);
    if (resuming && held_out_hash != meta.held_out_world_hash)
      throw CommandError("evolve --resume: the held-out world (" +
                         (cfg.held_out_world_file.empty() ? "the run's own" : cfg.held_out_world_file) + ", hash " +
                         (held_out_hash.empty() ? "none" : held_out_hash) + ") is not the one the run started with (" +
                         (meta.held_out_world_hash.empty() ? "none" : meta.held_out_world_hash) + ")");
    meta.held_out_world_hash = held_out_hash;
    meta.seed = cfg.seed;
    meta.profile = cfg.profile;
    meta.robot_hash = robot_hash;
    meta.profile_hash = profile_hash;
    meta.korevo_version = KOREVO_VERSION;

    // Refused before anything is allocated, rather than dying of bad_alloc.
    const int threads =
        o->workers > 0 ? o->workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const std::uint64_t need = evolve::estimated_memory_bytes(cfg, o->mpi ? 1 : threads),
                        have = evolve::physical_memory_bytes();
    if (have > 0 && need > have / 10 * 9)
      throw CommandError("evolve: population " + std::to_string(cfg.population) + " with " +
                         std::to_string(cfg.children()) + " children a generation needs about " +
                         std::to_string(need >> 20) + " MiB, more than this machine's " + std::to_string(have >> 20) +
                         " MiB allow (docs/evolution.md, \"Memory\")");
    std::unique_ptr<evolve::Evaluator> evaluator;
    if (o->mpi) {
      evaluator = evolve::make_mpi_evaluator(cfg, setup, mpi);
      if (!mpi.is_root()) {  // the evaluating ranks serve until rank 0 is done
        evolve::serve_mpi_evaluations(cfg, setup, mpi, o->levers);
        return;
      }
    } else {
      evaluator = std::make_unique<evolve::ThreadEvaluator>(cfg, setup, o->workers, o->levers);
    }
    if (!resuming) {
      std::error_code ec;
      fs::create_directories(out, ec);
      if (ec) throw CommandError(out + ": " + ec.message());
    }
    lock_run_folder(out);  // held until the process ends
    if (!resuming && fs::exists(out + "/" + evolve::kCheckpointFile))
      throw CommandError(out + " holds a run already: continue it with --resume " + out + " or choose another --out");
    check_run_identity(out, meta, resuming);
    // The configuration as the run read it, beside its results (the
    // checkpoint holds the same text; this is for people and results-page.sh).
    if (!fs::exists(out + "/config.toml")) write_file_or_throw(out + "/config.toml", meta.config_text);
    EvolveOutput output(out, cfg, meta, setup);
    evolve::Evolver evolver(cfg, *evaluator);
    evolver.on_failure = [&output](int g, const std::string& program, const std::string& reason) {
      output.log_failure(g, program, reason);
    };
    const std::string demes = cfg.demes > 1 ? " in " + std::to_string(cfg.demes) + " demes" : "";
    std::printf(
        "korevo evolve: population %d%s, %d children a generation, %d runs of %.0f s, %s, %s, seed %llu, "
        "output %s%s\n",
        cfg.population, demes.c_str(), cfg.children(), cfg.runs, cfg.simulation.seconds, cfg.camera.c_str(),
        evaluator->describe().c_str(), static_cast<unsigned long long>(cfg.seed), out.c_str(),
        resuming ? (", resuming after generation " + std::to_string(state.generation)).c_str() : "");
    std::fflush(stdout);
    auto after_generation = [&] {
      output.write_generation(state);
      if (!evolve::save_checkpoint(out, state, meta, err)) throw CommandError(err.to_string());
      progress(state, cfg, evolver.last_distinct(), o->no_assess ? 0 : o->assess_lines);
    };
    if (!resuming) {
      evolver.initialise(state);
      after_generation();
    }
    while (state.generation < cfg.generations) {
      evolver.next_generation(state);
      after_generation();
    }
    // A best whose omega ignores the line cannot win while a candidate
    // follows it: the behavioural probe on validation-domain lines (never
    // the assessment's), in the held-out world at the last generation's stage
    // (with restarts, the last an attempt reaches: a resumed run's probe is an
    // uninterrupted one's).
    const int probe_generation =
        cfg.restart_after > 0 ? std::min(state.generation, cfg.restart_after) : state.generation;
    const desktop::Twin probe_twin =
        evolve::held_out_twin(cfg, setup.robot, evolve::run_stage(cfg, probe_generation, 0));
    const std::uint64_t probe_lines =
        desktop::domain_seed(desktop::LineDomain::Validation, Rng::derive(cfg.seed, kProbeStream).next());
    const desktop::OmegaProbe probe(probe_twin, probe_lines, desktop::AssessmentConfig{});
    const auto follows = [&](const Program& p) { return probe.response(p, setup.profile).responds; };
    double validation = -1;
    bool follower = true;
    int best = evolver.pick_best(state, &validation, follows, &follower);
    // The adaptive budget: a best below the validation share, or one that
    // ignores the line, earns the run another generation (up to the limit).
    const auto wanting = [&] {
      return cfg.extend_below_validation > 0 && state.generation < cfg.extend_to_generations &&
             (!follower || (validation >= 0 && validation < cfg.extend_below_validation));
    };
    while (wanting()) {
      const bool restart = evolve::attempt_generation(cfg, state.generation + 1) == 0;
      std::printf(
          "the run's best holds %.3f of the oracle on the validation lines%s, under %.2f: one more "
          "generation (up to %d)%s\n",
          validation, follower ? "" : " and ignores the line", cfg.extend_below_validation, cfg.extend_to_generations,
          restart ? ", from a new population (evolution.restart_after)" : "");
      cfg.generations = meta.generations = state.generation + 1;  // a resume goes on from here
      evolver.next_generation(state);
      after_generation();
      best = evolver.pick_best(state, &validation, follows, &follower);
    }
    if (!follower)
      std::printf(
          "the run's best is flagged: no candidate's omega responds to the line (carry the run on with "
          "--resume %s --generations N)\n",
          out.c_str());
    if (cfg.validation_lines > 0) output.write_validation(state, evolver.last_validation());
    output.write_final(state, evolver.last_validation()[static_cast<std::size_t>(best)], validation,
                       o->no_assess ? 0 : o->assess_lines);
  });
}

}  // namespace korevo::cli
