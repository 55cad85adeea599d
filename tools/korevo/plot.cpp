#include "plot.hpp"

#include <cstdio>

#include "korevo/files/file_read.hpp"
#include "korevo/files/file_write.hpp"

namespace korevo::cli {
namespace {

// A PNG ends with its IEND chunk: a file cut short by a full disk does not.
bool whole_png(const std::string& path) {
  std::string bytes;
  Error ignored;
  if (!files::read_file_bounded(path, std::size_t{256} << 20, "a plot", bytes, ignored)) return false;
  return bytes.size() >= 20 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         bytes.compare(bytes.size() - 12, 8, std::string("\0\0\0\0IEND", 8)) == 0;
}

}  // namespace

std::string plot_preamble(const std::string& png) { return "if (!exists(\"outfile\")) outfile = '" + png + "'\n"; }

bool plot_with_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                       const std::string& png, std::string& message) {
  Error err;
  if (!files::write_file(dir + "/" + script_name, script, err)) {
    message = err.to_string();
    return false;
  }
  const std::string draft = files::temporary_name(png) + ".png";
  const std::string cmd = "cd '" + dir + "' && gnuplot -e \"outfile='" + draft + "'\" '" + script_name + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    message = "cannot start gnuplot";
    return false;
  }
  char buf[256];
  message.clear();
  while (fgets(buf, sizeof buf, p)) message += buf;
  const bool ran = pclose(p) == 0;
  const std::string drawn = dir + "/" + draft, target = dir + "/" + png;
  if (!ran || !whole_png(drawn)) {
    std::remove(drawn.c_str());
    if (ran) message = target + ": gnuplot drew no whole PNG (a full disk?) " + message;
    return false;
  }
  if (!files::install_file(drawn, target, err)) {
    message = err.to_string();
    return false;
  }
  return true;
}

}  // namespace korevo::cli
