// libFuzzer target: the configuration reader, both of its formats (robot
// description and cost profile), on any bytes. It must refuse or accept
// without crashing, overflowing its stack (keys nested 300,000 deep) or
// reading past its input, and every refusal must say why.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "korevo/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace korevo;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Error err;
  config::RobotDescription robot;
  if (!config::parse_robot(text, "fuzz.toml", robot, err) && err.message.empty()) std::abort();
  err = {};
  CostProfile profile;
  config::ProfileInfo info;
  if (!config::parse_profile(text, "fuzz.toml", profile, info, err) && err.message.empty()) std::abort();
  return 0;
}
