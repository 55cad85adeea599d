// korevo arena: the floor of a seeded world (spots and line) as an image to
// project onto the lab floor, as the paper's setup does with its LCD
// projector, so that the same line can be run in simulation and for real.
#include <cstdio>
#include <memory>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/desktop/run.hpp"
#include "korevo/desktop/image_file.hpp"
#include "korevo/desktop/world.hpp"

namespace korevo::cli {

void add_arena_command(CLI::App& app) {
  struct Options {
    std::uint64_t seed = 1;
    std::string out, size = "1000x1000", world;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("arena",
                                     "Write the floor of a seeded world (the 5 m x 5 m floor with its spots "
                                     "and line, north up) as an image to project onto the lab floor");
  cmd->add_option("--seed", o->seed, "world seed (the same seed gives the same line and spots)")->capture_default_str();
  cmd->add_option("--out", o->out, "output image (PNG or PGM)")->required();
  cmd->add_option("--world", o->world,
                  "world file (configs/worlds/*.toml; default: the built-in paper world); the "
                  "paper scenario's line begins at the start of run 1 of --seed");
  cmd->add_option("--size", o->size, "image size WxH in pixels; the square floor is centred, margins black")
      ->capture_default_str();
  cmd->callback([o] {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(o->size.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 10 || h < 10 || w > 20000 ||
        h > 20000)
      throw CommandError("arena: --size must be WxH with 10..20000 pixels each, got '" + o->size + "'");
    WorldOptions world_options;
    world_options.file = o->world;
    // The world of `korevo simulate --seed S`'s first run: its line and start.
    const desktop::World world = desktop::make_scenario(o->seed, 0, world_options.load()).world;
    const int side = std::min(w, h);
    const GrayImage floor = desktop::render_floor(world, side / world.config.floor_size_m);
    GrayImage canvas{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
    const int x0 = (w - floor.width) / 2, y0 = (h - floor.height) / 2;
    for (int r = 0; r < floor.height; ++r)
      std::copy_n(floor.pixels.begin() + static_cast<std::ptrdiff_t>(r) * floor.width, floor.width,
                  canvas.pixels.begin() + static_cast<std::ptrdiff_t>(r + y0) * w + x0);
    Error err;
    if (!desktop::save_gray_png(o->out, canvas, err)) throw CommandError(err.to_string());
    std::printf("arena seed %llu: line %.3f m in %d segments of %.4f m, %zu spots -> %s (%.1f px/m)\n",
                static_cast<unsigned long long>(o->seed), world.line.length(), world.config.segments,
                world.line.length() / world.config.segments, world.spots.size(), o->out.c_str(),
                side / world.config.floor_size_m);
  });
}

}  // namespace korevo::cli
