#pragma once
// Plots are drawn by gnuplot from a script written next to the data, so a
// user can rerun or edit it (`cd DIR && gnuplot SCRIPT`).
#include <string>

namespace korevo::cli {

// The first lines of a plot script: the PNG it writes, `outfile`, is `png`
// unless the command line sets it (gnuplot -e "outfile='...'").
std::string plot_preamble(const std::string& png);

// Writes `script` as DIR/SCRIPT_NAME and runs gnuplot on it in DIR, drawing
// into a draft of DIR/PNG that takes the name only once gnuplot succeeded and
// the PNG is whole (the one output rule, korevo/files/file_write.hpp).
// False with what went wrong (gnuplot's own output, or the file's error) in
// `message`; no draft is left behind.
bool plot_with_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                       const std::string& png, std::string& message);

}  // namespace korevo::cli
