#pragma once
// Where an evolved program comes from, in its file's header: hashes of the
// evolution configuration, the robot description and the cost profile it was
// evolved with, the world's settings (desktop::world_hash), its seed and
// generation. The robot program compares the hashes with the files it runs
// with and warns when they differ; the desktop commands compare the world.
//   ; korevo-provenance config=<hex> robot=<hex> profile=<hex> world=<hex> seed=<n> generation=<g>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace korevo::config {

// FNV-1a, 64 bits, as 16 lower-case hex digits: enough to tell files apart
// (not a cryptographic hash).
std::string hash_hex(std::string_view bytes);
// The hash of a file's bytes; false when it cannot be read.
bool file_hash(const std::string& path, std::string& hex);

struct Provenance {
  bool present = false;
  std::string config, robot, profile, world;  // hashes
  std::uint64_t seed = 0;
  int generation = 0;
};

std::string format_provenance(const Provenance& p);  // the comment line's text, without "; "
Provenance read_provenance(std::string_view program_text);

// Warnings, one a line, when the robot description or profile in use is not
// the one the program was evolved with (none when there is no provenance).
std::vector<std::string> provenance_warnings(const Provenance& p, const std::string& robot_path,
                                             const std::string& profile_path);

}  // namespace korevo::config
