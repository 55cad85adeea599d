#pragma once
// Everything an evolution run is made of, each parameter with its default
// and meaning (Open BEAGLE's self-describing parameters): the defaults are
// the seed paper's setup (Table 1 and section 3). configs/paper.toml spells
// them out; docs/evolution.md explains each.
#include <cstdint>
#include <string>

#include "korevo/config/config.hpp"
#include "korevo/desktop/simulation.hpp"
#include "korevo/desktop/twin.hpp"
#include "korevo/evolve/breeding.hpp"

namespace korevo::evolve {

struct FitnessWeights {
  double visited = 1.0;       // phi: the fraction of the line's segments visited (the paper's)
  double near = 0.0;          // the fraction of the run spent within the visit distance of the line
  double collinearity = 0.0;  // mean |cos| of heading against the line while near it, times the near fraction
  // Each run's score divided by the oracle's fitness on its line (its share
  // of what the line allows), so that a short or hard line counts as much as
  // an easy one. False: the paper's plain mean.
  bool oracle_share = false;
};

enum class Survival : std::uint8_t { Decimate, Lexicase };

struct EvolutionConfig {
  // [evolution]
  std::uint64_t seed = 1;  // every random stream derives from it
  int population = 100;    // N, the parents kept by decimation
  int generations = 50;    // generations after generation 0
  // A run whose best holds less than this share of the oracle on the
  // validation lines after its generations, or whose omega ignores the
  // line, goes on a generation at a time until it does, up to
  // extend_to_generations (0: off, the paper's fixed budget).
  double extend_below_validation = 0.0;
  int extend_to_generations = 0;
  // Independent restarts: > 0, the population starts over after every this
  // many generations: generation restart_after + 1 is a new generation 0
  // (draws of its own, the stages and the search curriculum from their
  // first generation again), and so on, while the hall of fame and the
  // validated programs carry over, so that the run's best is picked among
  // every attempt's. With the adaptive budget a run still wanting at the end
  // of an attempt gets a new population, not more generations of one that
  // has settled (and, settled, rarely moves). 0: one population for the
  // whole run (the paper's).
  int restart_after = 0;
  double oversize_ratio = 7.0;       // the oversize operator's ratio
  bool ratio_counts_parents = true;  // true: ratio x N individuals in all, (ratio - 1) N children (Open BEAGLE
                                     // >= 3.0.2); false: ratio x N children
  // Who survives: "decimate" keeps the N best by fitness (the paper's);
  // "lexicase" keeps the best, then draws the other N - 1 from parents and
  // children by epsilon-lexicase without replacement, so that no single
  // strategy fills the population.
  Survival survival = Survival::Decimate;
  // Islands (Whitley, Rana and Heckendorn 1999): the population split into
  // this many demes of equal size, each breeding and surviving on its own,
  // so that one strategy cannot take every slot; every migration_interval
  // generations each deme's best `migrants` replace the worst of the next
  // deme (a ring). 1: one population (the paper's).
  int demes = 1;
  int migration_interval = 5;
  int migrants = 1;
  int deme_size() const { return population / demes; }
  // [initialisation]
  GeneratorConfig generator;  // ramped half-and-half depths 2..5
  // Generation 0 draws this many times the population and keeps the
  // population of them by the survival rule: more starting material for
  // the same population (1: the paper's).
  int initial_ratio = 1;
  // [operators]
  BreedingConfig breeding;
  // [evaluation]
  int runs = 3;  // q: runs per individual, each on its own line and start
  bool reevaluate_parents =
      true;  // parents meet the generation's new lines too (the paper tests every individual every generation)
  int lines_every = 1;  // new training lines every this many generations (1: the paper's, new each generation)
  // > 0: the generation draws this many lines, and each individual runs on
  // `runs` of them of its own (chosen from its program's hash, so that the
  // same program meets the same lines), as the paper's evaluation placed
  // every individual's robots at random. 0: every individual on the same
  // `runs` lines (korevo's fair comparison). Not with lexicase, whose cases
  // are the runs.
  int line_pool = 0;
  int validation_lines =
      0;  // > 0: the run's best is the one of validation_candidates best on this many validation lines
  int validation_candidates = 10;
  // > 0 (with validation_lines): each generation's this many best join a
  // hall of fame, validated with the final candidates.
  int hall_of_fame = 0;
  // The stages of the validation lines. False ("newest"): the last
  // generation's, as its runs met them. True ("every"): gray, black and
  // black + fog in turn, line k in the k-th (mod 3), so that the run's best
  // is the candidate that does best in every stage its user will meet, not
  // a specialist of the stage it was last selected in.
  bool validate_every_stage = false;
  // The noise of the validation lines. False ("envelope"): the training
  // runs' (the noise envelope when it is on). True ("both"): in each stage
  // every second validation line without the envelope, so that the run's
  // best is not a controller that works only when the camera is noisy
  // (clean runs are what `korevo assess` reports first).
  bool validate_without_noise = false;
  std::string camera = "planar";         // planar or osmesa
  desktop::SimulationConfig simulation;  // test time 20 s, physics step, visit distance, food, noise
  FitnessWeights fitness;
  // [stages] the paper's incremental realism
  int black_background_from = 15;  // medium gray background before this generation, black from it
  int fog_from = 30;               // linear fog from this generation (not before the black background)
  // True: once a later stage is reached the runs keep meeting the earlier
  // ones, and so do the validation lines, so that what is bred and picked
  // for the final stage still works in the first. Run k takes the k-th
  // entry (cyclically) of: the newest stage `newest_weight` times, then each
  // earlier stage met, newest first. False: every run in the generation's
  // stage (the paper's).
  bool keep_earlier = false;
  int newest_weight = 1;
  // A curriculum of scenarios: from generation search_from, the last
  // search_share of each individual's runs start away from the line (the
  // search scenario) and the others in the world's own scenario, so that a
  // population that has learnt to follow the line learns to find it while it
  // keeps following. -1: every run in the world's scenario.
  int search_from = -1;
  double search_share = 1.0;
  // [world]
  std::string world_file;      // world file (configs/worlds/*.toml); empty: the built-in paper world
  desktop::WorldConfig world;  // read from world_file
  // The world of the held-out lines: the validation that picks the run's
  // best, the behavioural probe, the best's paths and the final assessment.
  // A run may train on easier lines than those it is judged on (a
  // curriculum); empty: world_file's.
  std::string held_out_world_file;
  desktop::WorldConfig held_out_world;  // read from held_out_world_file, or world
  // [robot]
  std::string robot = config::kDefaultRobotPath;  // robot description
  std::string profile;                            // cost profile; empty: the robot description's

  int children() const;  // children bred each generation
};

// Reads an evolution configuration strictly: an unknown, ill-typed or
// out-of-range key is refused with file:line:column and its key path.
bool load_evolution_config(const std::string& path, EvolutionConfig& out, Error& err);
bool parse_evolution_config(const std::string& text, const std::string& source_name, EvolutionConfig& out, Error& err);

// A generation's attempt (0 until the first restart) and its generation
// within the attempt (restart_after), which the stages and the search
// curriculum follow: the generation itself without restarts.
int attempt_of(const EvolutionConfig& c, int generation);
int attempt_generation(const EvolutionConfig& c, int generation);

// The visual stage of a generation, and what the camera sees in it.
desktop::Stage stage_of(const EvolutionConfig& c, int generation);
// The stage run `run` of a generation meets: the generation's, or with
// stages.keep_earlier the run-th of the cycle over the stages met so far.
desktop::Stage run_stage(const EvolutionConfig& c, int generation, int run);
// The scenario a generation's run `run` is in: the world's, or the search
// scenario once stages.search_from is reached (for the last search_share of
// the runs).
desktop::ScenarioKind run_scenario(const EvolutionConfig& c, int generation, int run);
// The stage validation line `line` meets after `generation`: run_stage's, or
// with evaluation.validation_stages = "every" each stage in turn.
desktop::Stage validation_stage(const EvolutionConfig& c, int generation, int line);

// What a run of `c` with `workers` evaluation threads holds in memory at
// its peak, from above: the programs of the population and the children
// (fixed-size, kMaxNodes nodes each) with their copies while breeding and
// sorting, their evaluations, the checkpoint's text, and every worker's
// interpreter and cameras.
std::uint64_t estimated_memory_bytes(const EvolutionConfig& c, int workers);
// The machine's physical memory in bytes (0 when unknown).
std::uint64_t physical_memory_bytes();
// The twin a generation's run `run` is made in: the robot, the run's world,
// simulation settings and camera, in the run's stage.
desktop::Twin run_twin(const EvolutionConfig& c, const config::RobotDescription& robot, int generation, int run);
// The same in a given stage.
desktop::Twin stage_twin(const EvolutionConfig& c, const config::RobotDescription& robot, desktop::Stage stage);
// The held-out lines' twin in a given stage: stage_twin's in held_out_world.
desktop::Twin held_out_twin(const EvolutionConfig& c, const config::RobotDescription& robot, desktop::Stage stage);

}  // namespace korevo::evolve
