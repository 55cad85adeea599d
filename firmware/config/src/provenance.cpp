#include "korevo/config/provenance.hpp"

#include "korevo/files/file_read.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace korevo::config {

std::string hash_hex(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

bool file_hash(const std::string& path, std::string& hex) {
  std::string text;
  Error err;
  if (!files::read_file_bounded(path, std::size_t{64} << 20, "a file whose hash is kept", text, err)) return false;
  hex = hash_hex(text);
  return true;
}

std::string format_provenance(const Provenance& p) {
  return "korevo-provenance config=" + p.config + " robot=" + p.robot + " profile=" + p.profile +
         (p.world.empty() ? "" : " world=" + p.world) + " seed=" + std::to_string(p.seed) +
         " generation=" + std::to_string(p.generation);
}

Provenance read_provenance(std::string_view text) {
  Provenance p;
  const std::string_view tag = "; korevo-provenance ";
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t nl = text.find('\n', at);
    const std::string_view line = text.substr(at, nl == std::string_view::npos ? std::string_view::npos : nl - at);
    if (line.substr(0, tag.size()) == tag) {
      std::istringstream words{std::string(line.substr(tag.size()))};
      std::string w;
      while (words >> w) {
        const std::size_t eq = w.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = w.substr(0, eq), value = w.substr(eq + 1);
        if (key == "config")
          p.config = value;
        else if (key == "robot")
          p.robot = value;
        else if (key == "profile")
          p.profile = value;
        else if (key == "world")
          p.world = value;
        else if (key == "seed")
          p.seed = std::strtoull(value.c_str(), nullptr, 10);
        else if (key == "generation")
          p.generation = std::atoi(value.c_str());
      }
      p.present = !p.robot.empty() || !p.profile.empty();
      return p;
    }
    if (nl == std::string_view::npos) break;
    at = nl + 1;
  }
  return p;
}

std::vector<std::string> provenance_warnings(const Provenance& p, const std::string& robot_path,
                                             const std::string& profile_path) {
  std::vector<std::string> out;
  if (!p.present) return out;
  std::string h;
  if (!p.robot.empty() && file_hash(robot_path, h) && h != p.robot)
    out.push_back("warning: " + robot_path + " is not the robot description this program was evolved with (hash " + h +
                  ", evolved with " + p.robot + ")");
  if (!p.profile.empty() && file_hash(profile_path, h) && h != p.profile)
    out.push_back("warning: " + profile_path + " is not the cost profile this program was evolved with (hash " + h +
                  ", evolved with " + p.profile + ")");
  return out;
}

}  // namespace korevo::config
