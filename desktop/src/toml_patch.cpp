#include "korevo/desktop/toml_patch.hpp"

#include <algorithm>
#include <sstream>

namespace korevo::desktop {
namespace {

// The table a header line opens ("[ motors ]", "[\"motors\"]" -> motors), or
// "" for a line that is no header.
std::string header_name(const std::string& t) {
  if (t.size() < 2 || t[0] != '[' || t[1] == '[') return "";
  const std::size_t close = t.find(']');
  if (close == std::string::npos) return "";
  std::string name = t.substr(1, close - 1);
  name.erase(0, name.find_first_not_of(" \t"));
  name.erase(name.find_last_not_of(" \t") + 1);
  if (name.size() >= 2 && (name.front() == '"' || name.front() == '\'') && name.back() == name.front())
    name = name.substr(1, name.size() - 2);
  return name;
}

// How much deeper in brackets a value line leaves us (strings and comments
// skipped), to tell a multi-line array's lines from headers.
int bracket_change(const std::string& line) {
  int depth = 0;
  char quote = 0;
  for (char c : line) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      break;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return depth;
}

}  // namespace

std::string with_toml_values(const std::string& text, const std::vector<TomlValue>& values, const std::string& note) {
  std::vector<bool> done(values.size(), false);
  std::vector<std::string> seen_tables{""};
  std::istringstream in(text);
  std::ostringstream out;
  std::string line, table;
  int depth = 0;  // inside a multi-line array or inline table
  auto add_missing = [&](const std::string& t) {
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!done[k] && values[k].table == t) {
        out << values[k].key << " = " << values[k].value << "  # " << note << "\n";
        done[k] = true;
      }
  };
  while (std::getline(in, line)) {
    const std::size_t a = line.find_first_not_of(" \t");
    const std::string t = a == std::string::npos ? "" : line.substr(a);
    if (depth == 0 && !t.empty() && t[0] == '[') {
      const std::string name = header_name(t);
      if (!name.empty()) {
        add_missing(table);
        table = name;
        seen_tables.push_back(name);
        out << line << "\n";
        continue;
      }
    }
    bool replaced = false;
    if (depth == 0)
      for (std::size_t k = 0; k < values.size() && !replaced; ++k) {
        const std::string& key = values[k].key;
        if (values[k].table != table || t.compare(0, key.size(), key) != 0 || t.find('=') == std::string::npos ||
            t.find_first_not_of(" \t", key.size()) != t.find('='))
          continue;
        // The old value and comment stay, after the note.
        const std::size_t eq = t.find('='), hash = t.find('#');
        std::string was = t.substr(eq + 1, hash == std::string::npos ? std::string::npos : hash - eq - 1);
        was.erase(0, was.find_first_not_of(" \t"));
        was.erase(was.find_last_not_of(" \t") + 1);
        out << key << " = " << values[k].value << "  # " << note << "; was: " << was
            << (hash == std::string::npos ? "" : " " + t.substr(hash)) << "\n";
        done[k] = replaced = true;
      }
    if (!replaced) out << line << "\n";
    depth = std::max(0, depth + bracket_change(t));
  }
  add_missing(table);
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!done[k]) {
      out << "\n[" << values[k].table << "]\n";
      add_missing(values[k].table);
    }
  return out.str();
}

}  // namespace korevo::desktop
