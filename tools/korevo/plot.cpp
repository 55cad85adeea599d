#include "plot.hpp"

#include <cstdio>

namespace korevo::cli {

bool run_gnuplot(const std::string& dir, const std::string& script, std::string& output) {
  const std::string cmd = "cd '" + dir + "' && gnuplot '" + script + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    output = "cannot start gnuplot";
    return false;
  }
  char buf[256];
  output.clear();
  while (fgets(buf, sizeof buf, p)) output += buf;
  return pclose(p) == 0;
}

}  // namespace korevo::cli
