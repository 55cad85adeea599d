#pragma once
// The one error type of korevo's readers: what was wrong and where, the
// file (or the text's name) and the line and column when there is one
// place. Every program, configuration, world and evolution file reader
// reports through it, so every message has the same form:
//   configs/korebot.toml:12:1: drive.wheelbase_m: expected a number
#include <string>
#include <utility>

namespace korevo {

struct Error {
  std::string file;          // the file or text it concerns; "" when the message names it
  int line = 0, column = 0;  // 1-based; 0 when it concerns the whole input
  std::string message;       // what is wrong (a configuration's names its key first)

  // "file:line:column: message", leaving out what is not known.
  std::string to_string() const {
    std::string s = file;
    if (line > 0) s += (s.empty() ? "" : ":") + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "");
    return s.empty() ? message : s + ": " + message;
  }
};

// Sets `err` and says false, for readers that stop at the first error:
//   if (!in) return failure(err, {path, 0, 0, "cannot open"});
inline bool failure(Error& err, Error what) {
  err = std::move(what);
  return false;
}

}  // namespace korevo
