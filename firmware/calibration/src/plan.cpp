#include "korevo/calibration/plan.hpp"

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/program.hpp"

namespace korevo::calibration {
namespace {

// The filters' side comes from their scalar argument (primitives.md).
std::string filter_arg(int side) { return side == 3 ? "0" : side == 5 ? "0.4" : "0.9"; }
std::string mask_literal(int side) {
  std::string m = "[";
  for (int i = 0; i < side * side; ++i) m += (i ? " " : "") + std::to_string((i * 7) % 33 - 16);
  return m + "]";
}

}  // namespace

std::vector<CostPlan> cost_plans() {
  std::vector<CostPlan> out;
  const std::string base_scalar = "(ROOT 0 0)";
  const std::string base_matrix = "(ROOT (MMEAN IMAGE) 0)";
  for (int sig = 0; sig < kSignatureCount; ++sig) {
    const Signature& s = kSignatures[sig];
    if (is_free_leaf(s.op)) continue;
    const std::string name = op_name(s.op);
    auto add = [&](int entry, const std::string& with, const std::string& without, bool pp) {
      out.push_back({entry, with, without, pp});
    };
    switch (s.op) {
      case Op::ROOT:
        add(cost_entry(sig), base_scalar, "", false);
        break;
      case Op::WRITE:
        add(cost_entry(sig), "(ROOT (WRITE 0 0.75) 0)", base_scalar, false);
        break;
      case Op::CoGH:
      case Op::CoGV:
      case Op::MMEAN:
        add(cost_entry(sig), "(ROOT (" + name + " IMAGE) 0)", base_scalar, true);
        break;
      case Op::EXTRACT:
        add(cost_entry(sig), "(ROOT (MMEAN (EXTRACT IMAGE 0 0 1 1)) 0)", base_matrix, true);
        break;
      case Op::THRESH:
        add(cost_entry(sig), "(ROOT (MMEAN (THRESH IMAGE 100)) 0)", base_matrix, true);
        break;
      case Op::CONV:
        for (int side : {3, 5, 7})
          add(cost_entry(sig, side), "(ROOT (MMEAN (CONV IMAGE " + mask_literal(side) + ")) 0)", base_matrix, true);
        break;
      case Op::MAX:
      case Op::MIN:
      case Op::MEAN:
      case Op::MEDIAN:
      case Op::STDV:
        for (int side : {3, 5, 7})
          add(cost_entry(sig, side), "(ROOT (MMEAN (" + name + " IMAGE " + filter_arg(side) + ")) 0)", base_matrix,
              true);
        // A wide input: the camera-like image times 40 (about 1000 to 7700)
        // spans more than 256 values and exceeds 32768 / 9.
        for (int side : {3, 5, 7})
          if (has_wide_entry(s.op, side))
            add(cost_entry(sig, side, true), "(ROOT (MMEAN (" + name + " (MUL IMAGE 40) " + filter_arg(side) + ")) 0)",
                "(ROOT (MMEAN (MUL IMAGE 40)) 0)", true);
        break;
      case Op::IfThenElse:
        if (s.ret == Type::Scalar)
          add(cost_entry(sig), "(ROOT (IfThenElse 0 1 0.5 0.25) 0)", base_scalar, false);
        else
          add(cost_entry(sig), "(ROOT (MMEAN (IfThenElse 0 1 IMAGE IMAGE)) 0)", base_matrix, false);
        break;
      default: {  // ADD, SUB, MUL, DIV
        const bool a = s.args[0] == Type::Matrix, b = s.args[1] == Type::Matrix;
        if (!a && !b) {
          add(cost_entry(sig), "(ROOT (" + name + " 0.75 0.3) 0)", base_scalar, false);
        } else {
          const std::string x = a ? "IMAGE" : "0.75", y = b ? "IMAGE" : "0.3";
          add(cost_entry(sig), "(ROOT (MMEAN (" + name + " " + x + " " + y + ")) 0)", base_matrix, true);
        }
      }
    }
  }
  return out;
}

}  // namespace korevo::calibration
