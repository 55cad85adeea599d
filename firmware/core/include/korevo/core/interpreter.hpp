#pragma once
// The GP interpreter: evaluates a checked Program on the camera's gray image.
// All memory is owned by the Interpreter and sized once from limits.hpp; run()
// allocates nothing, throws nothing, uses no floating point, and recurses at
// most kMaxDepth deep. An Interpreter is big (see storage_bytes()): create one
// per thread, once, on the heap or in static storage.
#include <cstddef>
#include <csignal>
#include <cstdint>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/fixed.hpp"
#include "korevo/core/kernels.hpp"
#include "korevo/core/program.hpp"

namespace korevo {

class SharedSubtrees;

struct EvalResult {
  Fixed omega = 0;           // ROOT's first argument, rad/s (Q16.16), unclamped
  Fixed v = 0;               // ROOT's second argument, m/s (Q16.16), unclamped
  std::int64_t cycles = 0;   // XScale cycles of the executed primitives
  bool ok = true;            // false: no image yet, limits broken or interrupted (outputs are 0)
  bool interrupted = false;  // abandoned because the interrupt flag was set
};

// What the state primitives read in the next frame: the registers (READ,
// WRITE) and the program's last outputs (LASTOMEGA, LASTV).
struct ProgramState {
  Fixed reg[kStateRegisters] = {};
  Fixed last_omega = 0, last_v = 0;  // ROOT's unclamped outputs of the last evaluation that succeeded
  bool operator==(const ProgramState&) const = default;
};

class Interpreter {
 public:
  explicit Interpreter(const CostProfile& profile) : profile_(profile) {}

  // The image pipeline's last step: the gray image IMAGE returns. `gray` has
  // `stride` bytes a row (the Y plane of a YUV420 frame, say).
  // Returns false, and keeps the old image, if the size exceeds the limits.
  bool set_image(const std::uint8_t* gray, int width, int height, int stride);
  int image_width() const { return image_w_; }
  int image_height() const { return image_h_; }

  // Cycles of set_image under the profile (the frame read-out).
  std::int64_t image_cycles() const { return profile_.frame_readout.cycles(std::int64_t{image_w_} * image_h_); }

  // Evaluates p, which must have passed check_program. With `tally`, also
  // counts what each cost entry was charged for (calibration fits on it).
  EvalResult run(const Program& p, CostTally* tally = nullptr);

  // A flag (set by a signal handler: a stop, a time budget) checked before
  // every matrix operation; once it is non-zero the evaluation is abandoned
  // (ok false, interrupted true). Null, the default: never checked.
  void set_interrupt(const volatile std::sig_atomic_t* flag) { interrupt_ = flag; }

  // The desktop's lever (shared_subtrees.hpp): repeated matrix operations
  // and repeated CoGH, CoGV and MMEAN subtrees computed once a frame, each
  // occurrence charged as if computed. Null, the
  // default (and on the robot): every node is computed.
  void share_subtrees(SharedSubtrees* shared) { shared_ = shared; }

  // The state primitives' registers: zero at construction and after
  // reset_state(), which every run of a program begins with (a simulated run,
  // `korevo-robot run`, each program of an eval list). A run() that succeeds
  // commits its writes; one that fails leaves the state as it was. HIL repeats
  // of one frame restore the state before each repeat.
  void reset_state() { state_ = ProgramState{}; }
  const ProgramState& state() const { return state_; }
  void set_state(const ProgramState& s) { state_ = s; }

  const CostProfile& profile() const { return profile_; }
  static constexpr std::size_t storage_bytes();

 private:
  struct Value {
    Fixed scalar = 0;
    const Elem* data = nullptr;
    std::int16_t w = 0, h = 0;
    std::int8_t slot = -1;  // matrix slot owned by this value, -1 for none
    std::int16_t vn = -1;   // its value number when sharing (shared_subtrees.hpp), -1 for none
  };

  Value eval(const Program& p, int i);
  Value eval_matrix_op(const Program& p, int i, const Signature& sig);
  [[gnu::noinline]] Value eval_matrix_scalar(const Program& p, int i, const Signature& sig);
  Fixed matrix_scalar(Op op, const Value& m, int sig);
  [[gnu::noinline]] Value eval_state_op(const Program& p, int i);
  Elem* acquire(std::int8_t& slot);
  void charge(int entry, std::int64_t pixels) {
    cycles_ += profile_.op[entry].cycles(pixels);
    if (tally_) tally_->add(entry, pixels);
  }
  void release(const Value& v);

  CostProfile profile_;
  const Program* program_ = nullptr;
  std::int64_t cycles_ = 0;
  CostTally* tally_ = nullptr;
  std::uint32_t free_slots_ = 0;
  bool exhausted_ = false;
  bool interrupted_ = false;
  const volatile std::sig_atomic_t* interrupt_ = nullptr;
  SharedSubtrees* shared_ = nullptr;
  bool sharing_ = false;  // shared_ in use for this run (not while tallying)
  int image_w_ = 0, image_h_ = 0;
  Elem image_[kMaxPixels];
  Elem slots_[kMatrixSlots][kMaxPixels];
  kernels::FilterScratch scratch_;
  // The state primitives' registers (touched a few times a frame at most).
  ProgramState state_;          // what READ gives during a run
  ProgramState next_state_;     // what WRITE sets, committed when the run succeeds
  bool state_written_ = false;  // next_state_ holds this run's writes
};

constexpr std::size_t Interpreter::storage_bytes() { return sizeof(Interpreter); }

}  // namespace korevo
