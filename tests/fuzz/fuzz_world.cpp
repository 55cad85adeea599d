// libFuzzer target: world files, on any bytes. The reader must refuse or
// accept without crashing, and every refusal must say why; a world it
// accepts must be one the code behind it carries out: its lines generated
// in both scenarios and indexed for the fitness, whatever the ranges allow.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "korevo/desktop/line_index.hpp"
#include "korevo/desktop/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace korevo::desktop;
  const std::string text(reinterpret_cast<const char*>(data), size);
  korevo::Error err;
  WorldConfig c;
  if (!parse_world(text, "fuzz.toml", c, err)) {
    if (err.message.empty()) std::abort();
    return 0;
  }
  // A floor of many spots is drawn by the cameras, not here: generating and
  // indexing the line is what every run starts with.
  for (const ScenarioKind kind : {ScenarioKind::Paper, ScenarioKind::Search}) {
    c.scenario = kind;
    const World w = generate_world(1, c, Pose{0, 0, 0});
    const LineIndex index(w);
    if (index.segments() != c.segments) std::abort();
    // The line's own first point, on the floor, is on the line.
    const Vec2 p = w.polyline.front();
    const double inside = c.floor_size_m / 2 - 0.1;
    if (std::abs(p.x()) < inside && std::abs(p.y()) < inside && index.nearest(p.x(), p.y()).segment < 0) std::abort();
  }
  return 0;
}
