#pragma once
// The `eval` command's work, shared by `korevo eval` (desktop) and
// `korevo-robot eval` (robot), so that both print the same text by
// construction: each side only parses its command line and reads its images.
#include <cstdio>
#include <string>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/core/gray_file.hpp"

namespace korevo::eval {

struct EvalRequest {
  std::string program_path;  // one program file, or
  std::string list_path;     // a program list (one expression a line)
  std::vector<GrayImage> frames;
  std::vector<std::string> frame_names;  // for messages
};

// Writes the report (one program, first frame) or one line per program and
// frame (a list) to `out`. On failure returns false with `err` naming the file,
// line and reason; what was written before the failure stays written.
bool run_eval(const config::RobotSetup& setup, const EvalRequest& request, std::FILE* out, Error& err);

}  // namespace korevo::eval
