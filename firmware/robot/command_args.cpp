// The options korevo-robot's device commands share.
#include "command_args.hpp"

#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace korevo::robot {

bool parse(const char* cmd, int argc, char** argv, Args& a, std::string_view accepted) {
  auto accepts = [&](std::string_view word) {
    for (std::size_t at = accepted.find(word); at != std::string_view::npos; at = accepted.find(word, at + 1)) {
      const std::size_t end = at + word.size();
      if ((at == 0 || accepted[at - 1] == ' ') && (end == accepted.size() || accepted[end] == ' ')) return true;
    }
    return false;
  };
  for (int i = 0; i < argc; ++i) {
    const std::string s = argv[i];
    // An option of another command is refused by name, not ignored.
    if (s.size() > 2 && s[0] == '-' && s[1] == '-' && s != "--help" && !accepts(s)) {
      std::fprintf(stderr, "korevo-robot %s: %s is not an option of %s (try --help)\n", cmd, s.c_str(), cmd);
      return false;
    }
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "korevo-robot %s: %s needs a value\n", cmd, s.c_str());
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (s == "--help" || s == "-h") {
      a.help = true;
    } else if (s == "--libv4l2") {
      a.libv4l2 = true;
    } else if (s == "--config") {
      if (!value(a.config)) return false;
    } else if (s == "--profile") {
      if (!value(a.profile)) return false;
    } else if (s == "--out") {
      if (!value(a.out)) return false;
    } else if (s == "--telemetry") {
      if (!value(a.telemetry)) return false;
    } else if (s == "--listen") {
      if (!value(a.listen)) return false;
    } else if (s == "--motors") {
      a.motors = true;
    } else if (s == "--no-motors") {
      a.no_motors = true;
    } else if (s == "--quick") {
      a.quick = true;
    } else if (s == "--key") {
      if (!value(a.key)) return false;
    } else if (s == "--idle-timeout" || s == "--session-limit" || s == "--frame-budget-ms") {
      // Whole numbers from 1 up to a day (in their unit), digits only.
      if (!value(v)) return false;
      long x = 0;
      bool digits = !v.empty() && v.size() <= 9;
      for (const char c : v) digits = digits && c >= '0' && c <= '9', x = x * 10 + (c - '0');
      const long most = s == "--frame-budget-ms" ? 86'400'000L : 86'400L;
      if (!digits || x < 1 || x > most) {
        std::fprintf(stderr, "korevo-robot %s: %s: '%s' is not a whole number from 1 to %ld\n", cmd, s.c_str(),
                     v.c_str(), most);
        return false;
      }
      if (s == "--idle-timeout")
        a.idle_timeout_s = static_cast<int>(x);
      else if (s == "--session-limit")
        a.session_limit_s = static_cast<int>(x);
      else
        a.frame_budget_ms = static_cast<int>(x);
    } else if (s == "--seconds" || s == "--frames" || s == "--sessions") {
      if (!value(v)) return false;
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end || !(x >= 0) || x > 1e6) {
        std::fprintf(stderr, "korevo-robot %s: %s: '%s' is not a non-negative number\n", cmd, s.c_str(), v.c_str());
        return false;
      }
      if (s == "--seconds")
        a.seconds = x;
      else if (s == "--frames")
        a.frames = static_cast<int>(x);
      else
        a.sessions = static_cast<int>(x);
    } else if (!s.empty() && s[0] != '-' && a.positional.empty() && accepts("PROGRAM")) {
      a.positional = s;
    } else {
      std::fprintf(stderr, "korevo-robot %s: unexpected argument '%s' (try --help)\n", cmd, s.c_str());
      return false;
    }
  }
  return true;
}

bool parse_command(const char* cmd, int argc, char** argv, Args& a, std::string_view accepted, const char* usage,
                   const char* required, int& exit_code) {
  exit_code = 2;
  if (!parse(cmd, argc, argv, a, accepted)) return false;
  if (a.help) {
    std::fputs(usage, stdout);
    exit_code = 0;
    return false;
  }
  const std::string_view need = required ? required : "";
  const bool missing = (need == "PROGRAM" && a.positional.empty()) || (need == "--out" && a.out.empty()) ||
                       (need == "--listen" && a.listen.empty());
  if (missing) {
    std::fprintf(stderr, "korevo-robot %s: %s is required\n", cmd, required);
    std::fputs(usage, stderr);
    return false;
  }
  return true;
}

// The camera's system calls: raw, or through libv4l2 with --libv4l2.
hal::Syscalls* camera_calls(const char* cmd, const Args& a) {
  if (!a.libv4l2) return &hal::linux_syscalls();
  hal::Syscalls* s = hal::libv4l2_syscalls();
  if (!s) std::fprintf(stderr, "korevo-robot %s: --libv4l2: this build has no libv4l2 (KOREVO_LIBV4L2)\n", cmd);
  return s;
}

bool load(const char* cmd, const Args& a, config::RobotSetup& setup) {
  Error err;
  if (!config::load_setup(a.config, a.profile, setup, err)) {
    std::fprintf(stderr, "korevo-robot %s: %s\n", cmd, err.to_string().c_str());
    return false;
  }
  return true;
}

}  // namespace korevo::robot
