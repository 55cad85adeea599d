#pragma once
// Plots are drawn by gnuplot from a script written next to the data, so a
// user can rerun or edit it (`cd DIR && gnuplot SCRIPT`).
#include <string>

namespace korevo::cli {

// Runs `gnuplot SCRIPT` in `dir`; false with gnuplot's output in `output`.
bool run_gnuplot(const std::string& dir, const std::string& script, std::string& output);

}  // namespace korevo::cli
