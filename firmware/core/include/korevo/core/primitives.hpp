#pragma once
// The primitive set of the seed paper (Table 1) as an operator table: names,
// typed signatures and cost classes. Semantics are in docs/primitives.md.
#include <cstdint>

namespace korevo {

// The three value types of the constrained GP; Root is the type of ROOT only.
enum class Type : std::uint8_t { Scalar, Matrix, Mask, Root };

enum class Op : std::uint8_t {
  ADD,
  SUB,
  MUL,
  DIV,
  IfThenElse,
  MAX,
  MIN,
  MEAN,
  MEDIAN,
  STDV,
  CONV,
  THRESH,
  CoGH,
  CoGV,
  MMEAN,
  EXTRACT,
  IMAGE,
  Constant,
  MaskConstant,
  ROOT,
  READ,
  WRITE,  // state primitives (program format 2): registers kept between frames
  LASTOMEGA,
  LASTV,  // state terminals (program format 2): the program's outputs of the frame before
  Count_
};
inline constexpr int kOpCount = static_cast<int>(Op::Count_);

// One typed signature of an operator. Polymorphic operators (ADD on any mix of
// scalar and matrix, IfThenElse on scalars or matrices) have one signature per
// combination; a node stores which one it uses.
struct Signature {
  Op op;
  Type ret;
  std::uint8_t arity;
  Type args[5];
};

inline constexpr int kMaxArity = 5;

// All signatures, grouped by operator in Op order.
inline constexpr Signature kSignatures[] = {
    {Op::ADD, Type::Scalar, 2, {Type::Scalar, Type::Scalar}},
    {Op::ADD, Type::Matrix, 2, {Type::Scalar, Type::Matrix}},
    {Op::ADD, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::ADD, Type::Matrix, 2, {Type::Matrix, Type::Matrix}},
    {Op::SUB, Type::Scalar, 2, {Type::Scalar, Type::Scalar}},
    {Op::SUB, Type::Matrix, 2, {Type::Scalar, Type::Matrix}},
    {Op::SUB, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::SUB, Type::Matrix, 2, {Type::Matrix, Type::Matrix}},
    {Op::MUL, Type::Scalar, 2, {Type::Scalar, Type::Scalar}},
    {Op::MUL, Type::Matrix, 2, {Type::Scalar, Type::Matrix}},
    {Op::MUL, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::MUL, Type::Matrix, 2, {Type::Matrix, Type::Matrix}},
    {Op::DIV, Type::Scalar, 2, {Type::Scalar, Type::Scalar}},
    {Op::DIV, Type::Matrix, 2, {Type::Scalar, Type::Matrix}},
    {Op::DIV, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::DIV, Type::Matrix, 2, {Type::Matrix, Type::Matrix}},
    {Op::IfThenElse, Type::Scalar, 4, {Type::Scalar, Type::Scalar, Type::Scalar, Type::Scalar}},
    {Op::IfThenElse, Type::Matrix, 4, {Type::Scalar, Type::Scalar, Type::Matrix, Type::Matrix}},
    {Op::MAX, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::MIN, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::MEAN, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::MEDIAN, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::STDV, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::CONV, Type::Matrix, 2, {Type::Matrix, Type::Mask}},
    {Op::THRESH, Type::Matrix, 2, {Type::Matrix, Type::Scalar}},
    {Op::CoGH, Type::Scalar, 1, {Type::Matrix}},
    {Op::CoGV, Type::Scalar, 1, {Type::Matrix}},
    {Op::MMEAN, Type::Scalar, 1, {Type::Matrix}},
    {Op::EXTRACT, Type::Matrix, 5, {Type::Matrix, Type::Scalar, Type::Scalar, Type::Scalar, Type::Scalar}},
    {Op::IMAGE, Type::Matrix, 0, {}},
    {Op::Constant, Type::Scalar, 0, {}},
    {Op::MaskConstant, Type::Mask, 0, {}},
    {Op::ROOT, Type::Root, 2, {Type::Scalar, Type::Scalar}},
    // The node's value is the register (0 .. kStateRegisters - 1). READ gives
    // the register as the frame began; WRITE stores its argument for the next
    // frame and returns it. Within a frame, the order of evaluation does not
    // matter: reads never see the frame's own writes (the last write wins).
    {Op::READ, Type::Scalar, 0, {}},
    {Op::WRITE, Type::Scalar, 1, {Type::Scalar}},
    // ROOT's omega and V (unclamped) of the last frame whose evaluation
    // succeeded, 0 at the start of a run: memory without a WRITE (a turn
    // kept where the line left the view, a search kept going).
    {Op::LASTOMEGA, Type::Scalar, 0, {}},
    {Op::LASTV, Type::Scalar, 0, {}},
};
inline constexpr int kSignatureCount = sizeof(kSignatures) / sizeof(kSignatures[0]);

// The text names, as the paper spells them. Constants have no name: they are
// written as numbers and [mask] literals.
inline constexpr const char* kOpNames[kOpCount] = {"ADD",    "SUB",  "MUL",    "DIV",     "IfThenElse", "MAX",
                                                   "MIN",    "MEAN", "MEDIAN", "STDV",    "CONV",       "THRESH",
                                                   "CoGH",   "CoGV", "MMEAN",  "EXTRACT", "IMAGE",      "<constant>",
                                                   "<mask>", "ROOT", "READ",   "WRITE",   "LASTOMEGA",  "LASTV"};

// Primitives whose value depends on earlier frames (program format 2).
constexpr bool is_state_op(Op op) {
  return op == Op::READ || op == Op::WRITE || op == Op::LASTOMEGA || op == Op::LASTV;
}
// Those that name a register (a node's value): READ k, WRITE k x.
constexpr bool has_register(Op op) { return op == Op::READ || op == Op::WRITE; }
// Terminals written as a bare word: IMAGE, LASTOMEGA, LASTV.
constexpr bool is_bare_terminal(Op op) { return op == Op::IMAGE || op == Op::LASTOMEGA || op == Op::LASTV; }

constexpr const char* op_name(Op op) { return kOpNames[static_cast<int>(op)]; }
constexpr const char* type_name(Type t) {
  return t == Type::Scalar ? "Scalar" : t == Type::Matrix ? "Matrix" : t == Type::Mask ? "Mask" : "Root";
}

// Ranges of constants a program may hold (the loader refuses others).
inline constexpr int kMaskCoefMin = -16;  // mask coefficients are c / 16
inline constexpr int kMaskCoefMax = 16;
inline constexpr int kMaskCoefShift = 4;

}  // namespace korevo

namespace korevo {

// Index of op's first signature (the only one for terminals and ROOT).
constexpr int first_signature(Op op) {
  for (int s = 0; s < kSignatureCount; ++s)
    if (kSignatures[s].op == op) return s;
  return -1;
}

}  // namespace korevo
