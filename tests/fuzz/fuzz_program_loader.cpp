// libFuzzer target: the program loader must refuse or accept any input without
// crashing, and whatever it accepts must check, run, print and load again to
// the same program.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"

namespace {

korevo::Interpreter& interpreter() {
  static auto interp = [] {
    auto i = std::make_unique<korevo::Interpreter>(korevo::CostProfile{});
    static std::uint8_t img[24 * 18];
    for (std::size_t k = 0; k < sizeof img; ++k) img[k] = static_cast<std::uint8_t>(k * 37);
    i->set_image(img, 24, 18, 24);
    return i;
  }();
  return *interp;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto p = std::make_unique<korevo::Program>();
  static auto again = std::make_unique<korevo::Program>();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  korevo::Error err;
  // Both entry points: a whole file and a bare expression.
  const bool file_ok = korevo::parse_program(text, *p, err);
  if (!file_ok && !korevo::parse_expression(text, *p, err)) {
    if (err.message.empty()) __builtin_trap();  // a refusal always says why
    return 0;
  }
  if (!korevo::check_program(*p).ok) __builtin_trap();
  const korevo::EvalResult r = interpreter().run(*p);
  if (!r.ok) __builtin_trap();
  const std::string printed = korevo::format_program(*p);
  if (!korevo::parse_program(printed, *again, err)) __builtin_trap();
  if (korevo::format_program(*again) != printed) __builtin_trap();
  return 0;
}
