#pragma once
// The strict TOML reading shared by every korevo configuration (robot
// descriptions, cost profiles, evolution settings): toml++ without
// exceptions, every key checked for its type, and any key nobody asked for
// refused with its file, line, column and key path.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <string>

// toml++'s implementation is compiled once, in config/src/toml_implementation.cpp;
// its users see only the declarations (a quarter of the header-only build time).
#define TOML_EXCEPTIONS 0
#define TOML_HEADER_ONLY 0
#include <toml++/toml.h>

#include "korevo/config/config.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/core/text_excerpt.hpp"

namespace korevo::config {

// Reads one table strictly: each key read is remembered, and finish() reports
// any key nobody asked for.
class Table {
 public:
  Table(const std::string& file, const toml::table& t, std::string prefix, Error& err)
      : file_(file), t_(t), prefix_(std::move(prefix)), err_(err) {}

  bool ok() const { return ok_; }
  const toml::source_region& source() const { return t_.source(); }

  template <typename T>
  void get(const char* key, T& out, bool required = false) {
    seen_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) fail(t_.source(), name(key) + ": missing");
      return;
    }
    if constexpr (std::is_same_v<T, double>) {
      if (auto v = n->value<double>()) {
        if (!std::isfinite(*v)) fail(n->source(), name(key) + ": not a finite number");
        out = *v;
        return;
      }
      fail(n->source(), name(key) + ": expected a number");
    } else if constexpr (std::is_same_v<T, bool>) {
      if (auto v = n->value_exact<bool>()) {
        out = *v;
        return;
      }
      fail(n->source(), name(key) + ": expected true or false");
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      if (auto v = n->value_exact<std::int64_t>()) {
        if (*v < 0) fail(n->source(), name(key) + ": expected a non-negative integer");
        out = static_cast<std::uint64_t>(*v);
        return;
      }
      fail(n->source(), name(key) + ": expected an integer");
    } else if constexpr (std::is_same_v<T, int>) {
      if (auto v = n->value_exact<std::int64_t>()) {
        if (*v < INT32_MIN || *v > INT32_MAX) fail(n->source(), name(key) + ": integer out of range");
        out = static_cast<int>(*v);
        return;
      }
      fail(n->source(), name(key) + ": expected an integer");
    } else {
      if (auto v = n->value_exact<std::string>()) {
        out = *v;
        return;
      }
      fail(n->source(), name(key) + ": expected a string");
    }
  }

  const toml::table* sub(const char* key, bool required) {
    seen_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) fail(t_.source(), name(key) + ": missing table");
      return nullptr;
    }
    if (!n->is_table()) {
      fail(n->source(), name(key) + ": expected a table");
      return nullptr;
    }
    return n->as_table();
  }

  void finish() {
    for (auto&& [k, v] : t_)
      if (!seen_.count(std::string(k.str()))) fail(v.source(), name(text_excerpt(k.str()).c_str()) + ": unknown key");
  }

  // A check on a key already read: when `ok` is false, fails at the key's
  // line with its path ("motors.units_per_mps: must be in (0, 1e7]").
  void check(const char* key, bool ok, const std::string& what) {
    if (ok || !ok_) return;
    const toml::node* n = t_.get(key);
    fail(n ? n->source() : t_.source(), name(key) + ": " + what);
  }

  // A nested table failed: this one fails too, keeping the nested message.
  void absorb(const Table& nested) {
    if (!nested.ok()) ok_ = false;
  }

  void fail(const toml::source_region& at, const std::string& what) {
    if (!ok_) return;
    ok_ = false;
    err_ = Error{file_, static_cast<int>(at.begin.line), static_cast<int>(at.begin.column), what};
  }
  std::string name(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

 private:
  const std::string& file_;
  const toml::table& t_;
  std::string prefix_;
  Error& err_;
  std::set<std::string> seen_;
  bool ok_ = true;
};

// What korevo's configuration files may be before toml++ sees them: toml++
// limits the nesting of arrays and inline tables but not of dotted keys and
// table headers, and 300,000 levels of `a.a.a` overflow its stack.
inline constexpr int kMaxKeyDots = 32;

// Refuses, before toml++ sees it: text over kMaxConfigBytes; a line whose
// key path (outside strings and comments) has more than kMaxKeyDots dots;
// and a non-ASCII byte outside strings and comments, which TOML 1.0 never
// allows there and on which Debian's toml++ 3.3 reaches a
// __builtin_unreachable (undefined behaviour, found by
// tests/fuzz/fuzz_config.cpp). Strings and comments are told conservatively,
// so that no text toml++ reads as a bare token counts as one: a quote opens
// a string only where a value or a key begins (after '=', '[', '{', ',',
// '.' or at a line's start), a '#' a comment only after a space, a quote or
// a bracket, or at a line's start.
inline bool check_toml_limits(const std::string& text, const std::string& name, Error& err) {
  if (text.size() > kMaxConfigBytes) {
    err = Error{name, 0, 0, "larger than 1 MiB; not a korevo configuration"};
    return false;
  }
  enum class In { Text, Comment, Basic, Literal, MultiBasic, MultiLiteral } in = In::Text;
  int line = 1, column = 0, dots = 0;
  char last = 0;         // the last character outside strings on this line that is not a space (0: none yet)
  char previous = '\n';  // the character just before, spaces included
  auto at = [&](std::size_t i, const char* three) { return text.compare(i, 3, three) == 0; };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line, column = 0, previous = '\n';
      if (in != In::MultiBasic && in != In::MultiLiteral) in = In::Text, dots = 0, last = 0;
      continue;
    }
    switch (in) {
      case In::Comment:
        break;
      case In::Basic:
        if (c == '\\')
          ++i, ++column;
        else if (c == '"')
          in = In::Text, last = '"';
        break;
      case In::Literal:
        if (c == '\'') in = In::Text, last = '\'';
        break;
      case In::MultiBasic:
        if (c == '\\')
          ++i, ++column;
        else if (at(i, "\"\"\""))
          in = In::Text, i += 2, column += 2, last = '"';
        break;
      case In::MultiLiteral:
        if (at(i, "'''")) in = In::Text, i += 2, column += 2, last = '\'';
        break;
      case In::Text: {
        const bool value_starts = last == 0 || last == '=' || last == '[' || last == '{' || last == ',' || last == '.';
        const bool after_token = previous == ' ' || previous == '\t' || previous == '\n' || last == '"' ||
                                 last == '\'' || last == ']' || last == '}';
        if (c == '#' && after_token) {
          in = In::Comment;
        } else if (c == '"' && value_starts) {
          in = at(i, "\"\"\"") ? (i += 2, column += 2, In::MultiBasic) : In::Basic;
        } else if (c == '\'' && value_starts) {
          in = at(i, "'''") ? (i += 2, column += 2, In::MultiLiteral) : In::Literal;
        } else if (c == '.' && ++dots > kMaxKeyDots) {
          err = Error{name, line, column,
                      "keys nested deeper than " + std::to_string(kMaxKeyDots) + " levels; not a korevo configuration"};
          return false;
        } else if (static_cast<unsigned char>(c) >= 0x80) {
          err = Error{name, line, column, "a non-ASCII character outside a string or comment"};
          return false;
        }
        if (c != ' ' && c != '\t' && in == In::Text) last = c;
        break;
      }
    }
    previous = c;
  }
  return true;
}

// Parses TOML text after check_toml_limits; errors carry name:line:column.
inline bool parse_text(const std::string& text, const std::string& name, toml::table& out, Error& err) {
  if (!check_toml_limits(text, name, err)) return false;
  toml::parse_result r = toml::parse(text, name);
  if (!r) {
    const auto& e = r.error();
    err = Error{name, static_cast<int>(e.source().begin.line), static_cast<int>(e.source().begin.column),
                text_excerpt(e.description(), 200)};
    return false;
  }
  out = std::move(r).table();
  return true;
}

inline bool read_config_text(const std::string& path, std::string& text, Error& err) {
  return files::read_file_bounded(path, kMaxConfigBytes, "a configuration file", text, err);
}

inline bool check_format(Table& t, const char* expected) {
  std::string format;
  t.get("format", format, true);
  if (!t.ok()) return false;
  if (format != expected) {
    t.check("format", false, "is '" + text_excerpt(format) + "', expected '" + expected + "'");
    return false;
  }
  return true;
}

}  // namespace korevo::config
