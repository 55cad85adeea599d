#pragma once
// Files that are whole or absent: a temporary file, fsync, rename, fsync of
// the folder. Used for checkpoints, evolved programs, statistics, profiles,
// robot descriptions and the robot's calibration samples alike.
#include <string>

#include "korevo/core/error.hpp"

namespace korevo::files {

// False with `err` naming the file and the reason; the temporary is removed.
bool write_file_atomically(const std::string& path, const std::string& text, Error& err);

}  // namespace korevo::files
