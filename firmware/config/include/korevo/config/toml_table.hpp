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

#define TOML_EXCEPTIONS 0
#define TOML_HEADER_ONLY 1
#include <toml++/toml.h>

#include "korevo/config/config.hpp"

namespace korevo::config {

// Reads one table strictly: each key read is remembered, and finish() reports
// any key nobody asked for.
class Table {
 public:
  Table(const std::string& file, const toml::table& t, std::string prefix, ConfigError& err)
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
      if (auto v = n->value_exact<bool>()) { out = *v; return; }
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
      if (auto v = n->value_exact<std::string>()) { out = *v; return; }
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
      if (!seen_.count(std::string(k.str()))) fail(v.source(), name(std::string(k.str()).c_str()) + ": unknown key");
  }

  // A nested table failed: this one fails too, keeping the nested message.
  void absorb(const Table& nested) {
    if (!nested.ok()) ok_ = false;
  }

  void fail(const toml::source_region& at, const std::string& what) {
    if (!ok_) return;
    ok_ = false;
    err_.message = file_ + ":" + std::to_string(at.begin.line) + ":" + std::to_string(at.begin.column) + ": " + what;
  }
  std::string name(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

 private:
  const std::string& file_;
  const toml::table& t_;
  std::string prefix_;
  ConfigError& err_;
  std::set<std::string> seen_;
  bool ok_ = true;
};

inline bool parse_file(const std::string& path, toml::table& out, ConfigError& err) {
  if (!std::ifstream(path)) {
    err.message = path + ": cannot open";
    return false;
  }
  toml::parse_result r = toml::parse_file(path);
  if (!r) {
    const auto& e = r.error();
    err.message = path + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                  ": " + std::string(e.description());
    return false;
  }
  out = std::move(r).table();
  return true;
}

inline bool check_format(Table& t, const char* expected, ConfigError& err, const std::string& path) {
  std::string format;
  t.get("format", format, true);
  if (!t.ok()) return false;
  if (format != expected) {
    err.message = path + ": format is '" + format + "', expected '" + expected + "'";
    return false;
  }
  return true;
}

}  // namespace korevo::config
