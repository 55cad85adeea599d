#include "korevo/core/interpreter.hpp"

#include <algorithm>
#include <bit>

#include "korevo/core/shared_subtrees.hpp"

namespace korevo {
namespace {

constexpr std::uint32_t kAllSlots = kMatrixSlots == 32 ? 0xFFFFFFFFu : ((std::uint32_t{1} << kMatrixSlots) - 1);

// [0, 1] unit of an EXTRACT argument: |s| clamped, in Q16.16.
constexpr std::int64_t unit(Fixed s) { return std::min<std::int64_t>(fixed_abs(s), kOne); }

kernels::Arith arith_of(Op op) {
  switch (op) {
    case Op::ADD:
      return kernels::Arith::Add;
    case Op::SUB:
      return kernels::Arith::Sub;
    case Op::MUL:
      return kernels::Arith::Mul;
    default:
      return kernels::Arith::Div;
  }
}

kernels::Filter filter_of(Op op) {
  switch (op) {
    case Op::MAX:
      return kernels::Filter::Max;
    case Op::MIN:
      return kernels::Filter::Min;
    case Op::MEAN:
      return kernels::Filter::Mean;
    case Op::MEDIAN:
      return kernels::Filter::Median;
    default:
      return kernels::Filter::Stdv;
  }
}

}  // namespace

bool Interpreter::set_image(const std::uint8_t* gray, int width, int height, int stride) {
  if (width < 1 || height < 1 || width > kMaxWidth || height > kMaxHeight || stride < width) return false;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = gray + static_cast<std::ptrdiff_t>(y) * stride;
    Elem* out = image_ + y * width;
    for (int x = 0; x < width; ++x) out[x] = row[x];
  }
  image_w_ = width;
  image_h_ = height;
  return true;
}

Elem* Interpreter::acquire(std::int8_t& slot) {
  if (free_slots_ == 0) {  // unreachable for checked programs; fail safe
    slot = -1;
    exhausted_ = true;
    return slots_[0];
  }
  const int s = std::countr_zero(free_slots_);
  free_slots_ &= ~(std::uint32_t{1} << s);
  slot = static_cast<std::int8_t>(s);
  return slots_[s];
}

void Interpreter::release(const Value& v) {
  if (v.slot >= 0) free_slots_ |= std::uint32_t{1} << v.slot;
}

EvalResult Interpreter::run(const Program& p, CostTally* tally) {
  cycles_ = 0;
  tally_ = tally;
  if (tally_) tally_->clear();
  free_slots_ = kAllSlots;
  exhausted_ = false;
  interrupted_ = false;
  EvalResult r;
  if (image_w_ == 0 || p.count < 3) {
    r.ok = false;
    return r;
  }
  // A tally counts every occurrence's work, so it sees the program as written.
  sharing_ = shared_ && !tally_;
  if (sharing_) shared_->begin(p);
  state_written_ = false;
  const int c1 = 1, c2 = 1 + p.nodes[1].size;
  r.omega = eval(p, c1).scalar;
  r.v = eval(p, c2).scalar;
  charge(cost_entry(p.nodes[0].sig), 0);
  r.cycles = cycles_;
  r.interrupted = interrupted_;
  r.ok = !exhausted_ && !interrupted_;
  if (r.ok) {
    if (state_written_) state_ = next_state_;
    state_.last_omega = r.omega;
    state_.last_v = r.v;
  } else {
    r.omega = r.v = 0;
  }
  return r;
}

// CoGH, CoGV or MMEAN of m, charged, m released.
inline Fixed Interpreter::matrix_scalar(Op op, const Value& m, int sig) {
  const Fixed s = op == Op::CoGH   ? kernels::center_of_gravity_h(m.data, m.w, m.h)
                  : op == Op::CoGV ? kernels::center_of_gravity_v(m.data, m.w, m.h)
                                   : kernels::matrix_mean(m.data, m.w * m.h);
  charge(cost_entry(sig), std::int64_t{m.w} * m.h);
  release(m);
  return s;
}

Interpreter::Value Interpreter::eval(const Program& p, int i) {
  const Node& n = p.nodes[i];
  const Signature& sig = kSignatures[n.sig];
  Value out;
  switch (sig.op) {
    case Op::Constant:
    case Op::MaskConstant:
      charge(cost_entry(n.sig), 0);
      out.scalar = n.value;
      return out;
    case Op::IMAGE:
      charge(cost_entry(n.sig), 0);
      if (sharing_) out.vn = SharedSubtrees::kImage;
      out.data = image_;
      out.w = static_cast<std::int16_t>(image_w_);
      out.h = static_cast<std::int16_t>(image_h_);
      return out;
    case Op::READ:
    case Op::WRITE:
      return eval_state_op(p, i);
    case Op::LASTOMEGA:
    case Op::LASTV:
      charge(cost_entry(n.sig), 0);
      out.scalar = sig.op == Op::LASTOMEGA ? state_.last_omega : state_.last_v;
      return out;
    case Op::IfThenElse: {
      const int c0 = i + 1, c1 = c0 + p.nodes[c0].size;
      const int c2 = c1 + p.nodes[c1].size, c3 = c2 + p.nodes[c2].size;
      const Fixed a = eval(p, c0).scalar;
      const Fixed b = eval(p, c1).scalar;
      charge(cost_entry(n.sig), 0);
      return eval(p, a < b ? c2 : c3);  // only the branch taken runs
    }
    case Op::CoGH:
    case Op::CoGV:
    case Op::MMEAN: {
      if (sharing_) [[unlikely]]
        return eval_matrix_scalar(p, i, sig);
      out.scalar = matrix_scalar(sig.op, eval(p, i + 1), n.sig);
      return out;
    }
    default:
      break;
  }
  if (sig.ret == Type::Scalar) {  // ADD, SUB, MUL, DIV on two scalars
    const int c0 = i + 1;
    const Fixed a = eval(p, c0).scalar;
    const Fixed b = eval(p, c0 + p.nodes[c0].size).scalar;
    charge(cost_entry(n.sig), 0);
    switch (sig.op) {
      case Op::ADD:
        out.scalar = fixed_add(a, b);
        break;
      case Op::SUB:
        out.scalar = fixed_sub(a, b);
        break;
      case Op::MUL:
        out.scalar = fixed_mul(a, b);
        break;
      default:
        out.scalar = fixed_div(a, b);
        break;
    }
    return out;
  }
  return eval_matrix_op(p, i, sig);
}

// Out of eval's line: eval is the hot path, the state primitives are rare.
Interpreter::Value Interpreter::eval_state_op(const Program& p, int i) {
  const Node& n = p.nodes[i];
  Value out;
  if (kSignatures[n.sig].op == Op::READ) {
    out.scalar = state_.reg[n.value];
  } else {
    out.scalar = eval(p, i + 1).scalar;
    if (!state_written_) next_state_ = state_;  // the first write of the frame
    state_written_ = true;
    next_state_.reg[n.value] = out.scalar;
  }
  charge(cost_entry(n.sig), 0);
  return out;
}

// CoGH, CoGV and MMEAN while sharing (out of eval's line, so that the robot,
// which never shares, runs the code its profile was estimated on): a
// repeated CoGH, CoGV or MMEAN subtree (shared_subtrees.hpp) is evaluated
// once a frame, each occurrence charged the cycles that evaluation was.
Interpreter::Value Interpreter::eval_matrix_scalar(const Program& p, int i, const Signature& sig) {
  const int cls = shared_->scalar_class(i);
  Value out;
  if (cls != SharedSubtrees::kNone) {
    if (const SharedSubtrees::KeptScalar* kept = shared_->kept_scalar(cls)) {
      shared_->count_scalar_reuse();
      cycles_ += kept->cycles;
      out.scalar = kept->value;
      return out;
    }
  }
  const std::int64_t before = cycles_;
  out.scalar = matrix_scalar(sig.op, eval(p, i + 1), p.nodes[i].sig);
  if (cls != SharedSubtrees::kNone && !exhausted_ && !interrupted_)
    shared_->keep_scalar(cls, out.scalar, cycles_ - before);
  return out;
}

Interpreter::Value Interpreter::eval_matrix_op(const Program& p, int i, const Signature& sig) {
  Value arg[kMaxArity];
  for (int k = 0, c = i + 1; k < sig.arity; ++k, c += p.nodes[c].size) arg[k] = eval(p, c);

  Value out;
  if (interrupt_ && *interrupt_) {
    // Abandoned: the rest of the program runs on the image itself, with no
    // kernel computed and nothing charged, and the result is discarded.
    interrupted_ = true;
    for (int k = 0; k < sig.arity; ++k) release(arg[k]);
    out.data = image_;
    out.w = static_cast<std::int16_t>(image_w_);
    out.h = static_cast<std::int16_t>(image_h_);
    return out;
  }
  const bool window_filter =
      sig.op == Op::MAX || sig.op == Op::MIN || sig.op == Op::MEAN || sig.op == Op::MEDIAN || sig.op == Op::STDV;
  int side = 3;  // the window (or mask) side, for the cost entry
  if (window_filter)
    side = kernels::mask_side_from_scalar(arg[1].scalar);
  else if (sig.op == Op::CONV)
    side = p.masks[arg[1].scalar].side;
  bool costly = false;  // worth keeping for reuse
  if (sharing_) {
    SharedSubtrees::Key key;
    key.sig = p.nodes[i].sig;
    for (int k = 0, m = 0, s = 0; k < sig.arity; ++k) {
      if (sig.args[k] == Type::Matrix)
        key.in[m++] = arg[k].vn;
      else if (sig.args[k] == Type::Mask)
        key.param[s++] = shared_->canonical_mask(arg[k].scalar);
      else
        key.param[s++] = arg[k].scalar;
    }
    if (window_filter) key.param[0] = side;  // equal in value: every argument of one side is one window
    costly = window_filter || sig.op == Op::CONV || sig.op == Op::DIV;  // worth one of the few kept buffers
    out.vn = static_cast<std::int16_t>(shared_->value_number(key));
    if (const SharedSubtrees::Kept* kept = shared_->kept(out.vn)) {  // read-only, like IMAGE
      shared_->count_reuse();
      out.data = kept->data;
      out.w = kept->w;
      out.h = kept->h;
      charge(cost_entry(p.nodes[i].sig, side, kept->wide), std::int64_t{out.w} * out.h);
      for (int k = 0; k < sig.arity; ++k) release(arg[k]);
      return out;
    }
  }
  // A result that will be kept is computed in its kept buffer (no slot;
  // read-only from here on, like IMAGE); the others in a slot.
  Elem* const kept_buffer = costly ? shared_->reserve(out.vn) : nullptr;
  Elem* dst = kept_buffer ? kept_buffer : acquire(out.slot);
  out.data = dst;
  bool wide = false;  // the robot runs its kernel for wide inputs (kernels::FilterRoute)
  switch (sig.op) {
    case Op::ADD:
    case Op::SUB:
    case Op::MUL:
    case Op::DIV: {
      const kernels::Arith op = arith_of(sig.op);
      if (sig.args[0] == Type::Matrix && sig.args[1] == Type::Matrix) {
        // Different sizes: align the centres and keep the overlap.
        const Value& a = arg[0];
        const Value& b = arg[1];
        out.w = std::min(a.w, b.w);
        out.h = std::min(a.h, b.h);
        const int ax = (a.w - out.w) / 2, ay = (a.h - out.h) / 2;
        const int bx = (b.w - out.w) / 2, by = (b.h - out.h) / 2;
        if (a.w == b.w && a.h == b.h) {
          kernels::arith_mm(op, a.data, b.data, a.w * a.h, dst);
        } else {
          for (int y = 0; y < out.h; ++y)
            kernels::arith_mm(op, a.data + (y + ay) * a.w + ax, b.data + (y + by) * b.w + bx, out.w, dst + y * out.w);
        }
      } else {
        const bool scalar_first = sig.args[0] == Type::Scalar;
        const Value& m = scalar_first ? arg[1] : arg[0];
        const Fixed s = scalar_first ? arg[0].scalar : arg[1].scalar;
        out.w = m.w;
        out.h = m.h;
        kernels::arith_ms(op, m.data, s, scalar_first, m.w * m.h, dst);
      }
      break;
    }
    case Op::MAX:
    case Op::MIN:
    case Op::MEAN:
    case Op::MEDIAN:
    case Op::STDV:
      out.w = arg[0].w;
      out.h = arg[0].h;
      wide = kernels::filter(filter_of(sig.op), arg[0].data, out.w, out.h, side, dst, scratch_) ==
             kernels::FilterRoute::Wide;
      break;
    case Op::CONV: {
      const Mask& mask = p.masks[arg[1].scalar];
      out.w = arg[0].w;
      out.h = arg[0].h;
      kernels::convolve(arg[0].data, out.w, out.h, mask.coef, side, dst, scratch_);
      break;
    }
    case Op::THRESH:
      out.w = arg[0].w;
      out.h = arg[0].h;
      kernels::threshold(arg[0].data, out.w * out.h, arg[1].scalar, dst);
      break;
    case Op::EXTRACT: {
      const Value& m = arg[0];
      const int cw = std::max<int>(1, static_cast<int>((unit(arg[3].scalar) * m.w + kOne / 2) >> kFracBits));
      const int ch = std::max<int>(1, static_cast<int>((unit(arg[4].scalar) * m.h + kOne / 2) >> kFracBits));
      const int x0 = static_cast<int>((unit(arg[1].scalar) * (m.w - cw) + kOne / 2) >> kFracBits);
      const int y0 = static_cast<int>((unit(arg[2].scalar) * (m.h - ch) + kOne / 2) >> kFracBits);
      out.w = static_cast<std::int16_t>(cw);
      out.h = static_cast<std::int16_t>(ch);
      kernels::copy_window(m.data, m.w, x0, y0, cw, ch, dst);
      break;
    }
    default:
      break;
  }
  charge(cost_entry(p.nodes[i].sig, side, wide), std::int64_t{out.w} * out.h);
  if (kept_buffer) shared_->keep(out.vn, out.w, out.h, wide);
  for (int k = 0; k < sig.arity; ++k) release(arg[k]);
  return out;
}

}  // namespace korevo
