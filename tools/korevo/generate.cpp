// korevo generate: random well-typed programs (ramped half-and-half), as a
// program list, for tests, benchmarks and fidelity checks.
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "command_support.hpp"
#include "commands.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/evolve/generator.hpp"

namespace korevo::cli {

void add_generate_command(CLI::App& app) {
  struct Options {
    int count = 100;
    std::uint64_t seed = 1;
    int min_depth = 2, max_depth = 5;
    int state_registers = 0;
    bool last_outputs = false;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("generate",
                                     "Write random well-typed programs (ramped half-and-half) as a "
                                     "program list, one expression a line");
  cmd->add_option("--count", o->count, "how many programs")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_option("--min-depth", o->min_depth, "smallest tree depth")->check(CLI::Range(2, 17))->capture_default_str();
  cmd->add_option("--max-depth", o->max_depth, "largest tree depth")->check(CLI::Range(2, 17))->capture_default_str();
  cmd->add_option("--state-registers", o->state_registers,
                  "draw the state primitives READ and WRITE on this many registers (0: leave them out)")
      ->check(CLI::Range(0, kStateRegisters))
      ->capture_default_str();
  cmd->add_flag("--last-outputs", o->last_outputs,
                "draw the state terminals LASTOMEGA and LASTV (the program's outputs of the frame before)");
  cmd->add_option("--out", o->out, "output file (default: standard output)");
  cmd->callback([o] {
    if (o->min_depth > o->max_depth) throw CommandError("generate: --min-depth exceeds --max-depth");
    evolve::GeneratorConfig cfg;
    cfg.min_depth = o->min_depth;
    cfg.max_depth = o->max_depth;
    cfg.state_registers = o->state_registers;
    cfg.last_outputs = o->last_outputs;
    Rng rng(o->seed);
    auto p = std::make_unique<Program>();
    std::ostringstream out;
    out << "; korevo program list: " << o->count << " ramped half-and-half programs, seed " << o->seed << ", depths "
        << o->min_depth << ".." << o->max_depth << ", state registers " << o->state_registers
        << (o->last_outputs ? ", last outputs" : "") << "\n";
    for (int i = 0; i < o->count; ++i) {
      if (!evolve::ramped_program(rng, cfg, *p)) throw CommandError("generate: no program fits the limits");
      out << format_expression(*p) << "\n";
    }
    if (o->out.empty()) {
      std::cout << out.str() << std::flush;
      if (!std::cout) throw CommandError("generate: cannot write to standard output");
    } else {
      write_file_or_throw(o->out, out.str());
    }
  });
}

}  // namespace korevo::cli
