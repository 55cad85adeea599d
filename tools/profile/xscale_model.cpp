#include "xscale_model.hpp"

#include <array>

namespace korevo::profile {
namespace {

constexpr std::array<std::string_view, 16> kConditions = {"eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl",
                                                          "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le"};

bool is_condition(std::string_view s) {
  if (s == "al") return true;
  for (auto c : kConditions)
    if (s == c) return true;
  return false;
}

// m is `base` with an optional condition and 's' flag (either order), or a
// width / DSP suffix the caller names in `base`.
bool matches(std::string_view m, std::string_view base) {
  if (m.substr(0, base.size()) != base) return false;
  std::string_view rest = m.substr(base.size());
  if (rest.empty() || rest == "s" || is_condition(rest)) return true;
  if (rest.size() == 3 &&
      ((rest[0] == 's' && is_condition(rest.substr(1))) || (rest[2] == 's' && is_condition(rest.substr(0, 2)))))
    return true;
  // ldm / stm addressing modes: ldmia, ldmfd, ldmdb...
  return false;
}

bool starts(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

int count_registers(std::string_view ops) {
  const auto open = ops.find('{'), close = ops.find('}');
  if (open == std::string_view::npos || close == std::string_view::npos) return 1;
  int n = 1;
  for (auto i = open; i < close; ++i) {
    if (ops[i] == ',') ++n;
    if (ops[i] == '-') n += 2;  // a range r4-r7: roughly
  }
  return n;
}

bool lists_pc(std::string_view ops) {
  const auto open = ops.find('{');
  return open != std::string_view::npos && ops.find("pc", open) != std::string_view::npos;
}

}  // namespace

Classified classify(std::string_view m, std::string_view ops) {
  Classified c{InsnClass::Alu};
  if (starts(m, "ldm") || starts(m, "pop")) {
    c.cls = InsnClass::LoadMultiple;
    c.registers = count_registers(ops);
    c.writes_pc = lists_pc(ops);
    return c;
  }
  if (starts(m, "stm") || starts(m, "push")) {
    c.cls = InsnClass::StoreMultiple;
    c.registers = count_registers(ops);
    return c;
  }
  if (starts(m, "ldr")) {
    c.cls = InsnClass::Load;
    c.writes_pc = starts(ops, "pc,");
    return c;
  }
  if (starts(m, "str")) {
    c.cls = InsnClass::Store;
    return c;
  }
  if (matches(m, "bx") || matches(m, "blx")) {
    c.cls = InsnClass::PcWrite;
    return c;
  }
  if (matches(m, "b") || matches(m, "bl")) {
    c.cls = InsnClass::Branch;
    return c;
  }
  if (matches(m, "smull") || matches(m, "umull") || matches(m, "smlal") || matches(m, "umlal")) {
    c.cls = InsnClass::MulLong;
    return c;
  }
  if (matches(m, "mul") || matches(m, "mla")) {
    c.cls = InsnClass::Mul;
    return c;
  }
  if (starts(m, "smul") || starts(m, "smla")) {  // SMULxy, SMLAxy, SMULWy, SMLAWy, SMLALxy
    c.cls = InsnClass::MulDsp;
    return c;
  }
  if (starts(ops, "pc,") || starts(ops, "pc ")) {
    c.cls = InsnClass::PcWrite;  // mov pc, lr; add pc, ...
    return c;
  }
  for (std::string_view shift : {"lsl r", "lsr r", "asr r", "ror r", "lsl ip", "lsr ip", "asr ip", "lsl lr", "lsr lr",
                                 "asr lr", "lsl fp", "lsr fp", "asr fp", "lsl sl", "lsr sl", "asr sl"})
    if (ops.find(shift) != std::string_view::npos) {
      c.cls = InsnClass::AluRegShift;
      return c;
    }
  return c;
}

int cycles_x10(const Classified& c) {
  switch (c.cls) {
    case InsnClass::Alu:
      return 10;
    case InsnClass::AluRegShift:
      return 20;
    case InsnClass::Load:
      return c.writes_pc ? 70 : 20;
    case InsnClass::Store:
      return 10;
    case InsnClass::LoadMultiple:
      return 10 + 10 * c.registers + (c.writes_pc ? 50 : 0);
    case InsnClass::StoreMultiple:
      return 10 + 10 * c.registers;
    case InsnClass::Branch:
      return 15;
    case InsnClass::PcWrite:
      return 50;
    case InsnClass::Mul:
      return 20;
    case InsnClass::MulLong:
      return 30;
    case InsnClass::MulDsp:
      return 10;
    default:
      return 10;
  }
}

}  // namespace korevo::profile
