#pragma once
// Whole files of a bounded size: at most `max_bytes` + 1 bytes are ever
// read, so a FIFO that never ends or a huge file is refused, not read until
// memory runs out; a device (/dev/zero) is refused before any read. Used for checkpoints, telemetry, program lists,
// samples, images and the files whose hashes go into provenance.
#include <cstddef>
#include <string>

#include "korevo/core/error.hpp"

namespace korevo::files {

// False with `err` naming the file and the reason ("larger than N MiB, the
// limit for WHAT", "a device, not WHAT", "cannot open: ...").
bool read_file_bounded(const std::string& path, std::size_t max_bytes, const char* what, std::string& out, Error& err);

}  // namespace korevo::files
