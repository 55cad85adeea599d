#pragma once
// Every file korevo writes goes through write_file, whose rule depends on
// what the name is now:
//
// - a new name or a regular file: written whole or not at all (a temporary
//   file beside it, fsync, rename, fsync of the folder); a file that exists
//   keeps its mode (and, for root, its owner);
// - a symlink: followed, and its target replaced as above; a link to
//   nothing is refused, never replaced by a file;
// - a character device, FIFO or socket (/dev/stdout, a pipe, /dev/null):
//   written into directly, each write error reported (/dev/full: "No space
//   left on device");
// - a folder or a block device: refused.
//
// The temporary file is removed on every failure. Used for checkpoints,
// evolved programs, statistics, plots, profiles, robot descriptions, HIL and
// replay tables and the robot's calibration samples alike.
#include <functional>
#include <string>

#include "korevo/core/error.hpp"

namespace korevo::files {

// Checks what was written (in a temporary file named `draft`) before it
// takes the name: false with `why` keeps the name as it was.
using WriteCheck = std::function<bool(const std::string& draft, Error& why)>;

// False with `err` naming the file and the reason. With `check`, the text
// replaces nothing unless the check accepts it ("PATH: not written: WHY").
bool write_file(const std::string& path, const std::string& text, Error& err, const WriteCheck& check = nullptr);

// A temporary name beside `path` that no other writer uses at the same time
// (PATH.tmp.PID.N), for a file another program (gnuplot) or a library (giflib)
// writes before it is renamed into place.
std::string temporary_name(const std::string& path);

// Renames `draft` (a temporary of temporary_name) onto `path` by the rule
// above; `draft` is gone afterwards, whatever happens.
bool install_file(const std::string& draft, const std::string& path, Error& err);

}  // namespace korevo::files
