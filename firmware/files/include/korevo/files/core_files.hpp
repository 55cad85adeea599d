#pragma once
// The core's two file formats read from disk through the one bounded reader
// (file_read.hpp): the core itself parses text and bytes and opens nothing.
#include <string>

#include "korevo/core/error.hpp"
#include "korevo/core/gray_file.hpp"
#include "korevo/core/program.hpp"

namespace korevo::files {

// Reads and parses a program file (at most kMaxProgramFileBytes); `text`,
// when given, receives the file as read (its provenance comments, say).
bool load_program_file(const std::string& path, Program& out, Error& err, std::string* text = nullptr);

// A binary PGM or a .yuv frame of yuv_width x yuv_height (at most 16 MiB).
bool read_gray_file(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, Error& err);

}  // namespace korevo::files
