#pragma once
// Writing fitted values back into a TOML file that people keep: only the
// fitted keys' lines change, so the file's comments, order and other keys
// stay as they were. Used by fit-motors (the robot description) and
// compare-frames (the world file). The result is checked by reading it back
// before it replaces anything (tools/korevo/command_support.hpp).
#include <string>
#include <vector>

namespace korevo::desktop {

struct TomlValue {
  std::string table;  // "motors", "floor"; "" for the root table
  std::string key;
  std::string value;  // TOML text: "200", "0.0500"
};

// `text` with every value set: the key's line replaced by `key = value  #
// note` (its old value and comment kept after "; was:"), or the key added at
// the end of its table, or the table added at the end of the file.
std::string with_toml_values(const std::string& text, const std::vector<TomlValue>& values, const std::string& note);

}  // namespace korevo::desktop
