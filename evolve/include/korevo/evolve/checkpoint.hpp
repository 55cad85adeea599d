#pragma once
// The checkpoint written after every generation: the population with its
// fitness, the statistics so far, the configuration's text and the hashes of
// the robot description, the cost profile and the world. Random streams derive from the
// seed, the generation and the slot, so no generator state needs saving.
// Written atomically (a temporary file, fsync, rename, fsync of the folder),
// so a run killed at any moment leaves the previous checkpoint or the new
// one, never half of one; read strictly, with a checksum, so a damaged or
// mismatched checkpoint is refused whole.
#include <cstdint>
#include <string>

#include "korevo/evolve/evolver.hpp"

namespace korevo::evolve {

inline constexpr const char* kCheckpointFile = "checkpoint.json";

struct CheckpointMeta {
  std::string config_text;  // the evolution configuration, as read
  std::string config_name;  // where it was read from
  std::uint64_t seed = 0;   // the run's seed and cost profile (the configuration's, or the command line's)
  std::string profile;
  std::string robot_hash, profile_hash, world_hash;
  std::string held_out_world_hash;  // world.held_out_file's world (empty: the run's own)
  int generations = -1;             // the run's length as it was started or last extended (-1: the configuration's)
  std::string korevo_version;
};

bool save_checkpoint(const std::string& dir, const EvolutionState& state, const CheckpointMeta& meta, Error& err);
bool load_checkpoint(const std::string& path, EvolutionState& state, CheckpointMeta& meta, Error& err);
// The same from the file's text (`path` for messages); save_checkpoint reads
// every checkpoint back with it before the file is replaced.
bool parse_checkpoint(const std::string& text, const std::string& path, EvolutionState& state, CheckpointMeta& meta,
                      Error& err);

}  // namespace korevo::evolve
