#pragma once
// The text `korevo eval` and `korevo-robot eval` print: the same function on
// both sides, so their outputs can be compared byte for byte.
#include <cstdint>
#include <string>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/kinematics.hpp"
#include "korevo/core/program_text.hpp"

namespace korevo {

inline std::string format_eval_report(const EvalResult& r, const DriveCommand& c, std::int64_t frame_cycles,
                                      const CostProfile& profile) {
  const std::int64_t total = r.cycles + frame_cycles + profile.loop_overhead_cycles;
  const std::int64_t us = total * 1'000'000 / profile.cpu_hz;
  std::string s;
  s += "omega_radps   " + format_fixed(c.omega) + "   (program: " + format_fixed(r.omega) + ")\n";
  s += "v_mps         " + format_fixed(c.v) + "   (program: " + format_fixed(r.v) + ")\n";
  s += "left_mps      " + format_fixed(c.left) + "\n";
  s += "right_mps     " + format_fixed(c.right) + "\n";
  s += "cycles        " + std::to_string(r.cycles) + "\n";
  s += "frame_cycles  " + std::to_string(frame_cycles) + "\n";
  s += "loop_cycles   " + std::to_string(profile.loop_overhead_cycles) + "\n";
  s += "step_us       " + std::to_string(us) + "   (at " + std::to_string(profile.cpu_hz / 1'000'000) +
       " MHz, motor I2C " + std::to_string(profile.motor_command_us) + " us not included)\n";
  return s;
}

}  // namespace korevo

namespace korevo {

// One line of a batch evaluation (a program list over several images): the
// raw Q16.16 outputs, so that two builds can be compared exactly.
inline std::string format_eval_line(int program, int image, const EvalResult& r) {
  return std::to_string(program) + " " + std::to_string(image) + " " + std::to_string(r.omega) + " " +
         std::to_string(r.v) + " " + std::to_string(r.cycles) + (r.ok ? "" : " failed") + "\n";
}

}  // namespace korevo
