#pragma once
// The hardware-in-the-loop protocol between `korevo hil` (the desktop, which
// runs the simulated world) and `korevo-robot hil` (the robot, which runs the
// program on each frame). Every message is a 12-byte header, a payload and,
// on a session with a shared key, a 32-byte tag:
//
//   magic "KVHL" | version u16 | type u8 | flags u8 | payload length u32   (little-endian)
//
// flags bit 0: a tag follows the payload (message_auth.hpp computes and
// checks it; the codec only carries it). The session, in order
// (docs/calibration.md):
//   desktop -> Hello (image size, repeats, nonce, program text)
//   robot   -> Ready (cpu_hz, clock resolution, frame budget, nonce, what it is)   or Error
//   desktop -> Frame (sequence, image size, Y plane)          any number of times
//   robot   -> Answer (sequence, status, outputs, cycles, measured times)
//   desktop -> Bye;  robot -> Bye
// Either side may send Error (a message) and close. Anything malformed,
// oversized or out of order is refused: the decoder below never reads past
// its input, and the limits bound every allocation. Standard library only.
#include <cstddef>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "korevo/core/error.hpp"
#include "korevo/core/limits.hpp"

namespace korevo::hil {

// 2: the flags byte and tags, nonces in Hello and Ready, the frame budget,
// the Answer's status.
inline constexpr std::uint16_t kVersion = 2;
inline constexpr std::size_t kHeaderBytes = 12;
inline constexpr std::uint8_t kFlagTagged = 1;
inline constexpr std::size_t kTagBytes = 32;
inline constexpr std::size_t kNonceBytes = 16;
using Nonce = std::array<std::uint8_t, kNonceBytes>;
inline constexpr std::size_t kMaxProgramBytes = 64 * 1024;
inline constexpr std::size_t kMaxTextBytes = 1024;
inline constexpr std::uint16_t kMaxRepeats = 1000;
// The largest payload of any message: a Hello with the longest program, or
// a Frame of the largest image.
inline constexpr std::size_t kMaxPayloadBytes =
    28 + kMaxProgramBytes > 8 + std::size_t{kMaxPixels} ? 28 + kMaxProgramBytes : 8 + std::size_t{kMaxPixels};

enum class Type : std::uint16_t { Hello = 1, Ready = 2, Frame = 3, Answer = 4, Bye = 5, Error = 6 };
const char* type_name(Type t);

struct Header {
  std::uint16_t version = kVersion;
  Type type = Type::Bye;
  bool tagged = false;       // a kTagBytes tag follows the payload
  std::uint32_t length = 0;  // of the payload, without the tag
};

struct Hello {
  std::uint16_t width = 0, height = 0;  // of every Frame to come
  std::uint16_t repeats = 1;            // evaluations a frame, timed together (coarse clocks)
  std::string program;                  // one expression (program-format.md)
  Nonce nonce{};                        // fresh and random on a keyed session, else zeros
};
struct Ready {
  std::int32_t cpu_hz = 0;  // of the robot's cost profile
  std::uint32_t clock_resolution_ns = 0;
  std::string robot;                       // version, kernel, machine
  std::uint32_t frame_budget_ms = 60'000;  // a frame's evaluations longer than this are abandoned
  Nonce nonce{};
};
struct Frame {
  std::uint32_t sequence = 0;
  std::uint16_t width = 0, height = 0;
  const std::uint8_t* gray = nullptr;  // width * height bytes, rows packed; points into the payload
};
enum class AnswerStatus : std::uint8_t {
  Failed = 0,  // the evaluation broke the interpreter's limits; outputs are 0
  Ok = 1,
  OverBudget = 2,  // abandoned at the frame budget; outputs are 0, times are the budget's
};
struct Answer {
  std::uint32_t sequence = 0;
  AnswerStatus status = AnswerStatus::Failed;
  std::int32_t omega_q16 = 0, v_q16 = 0;
  std::int64_t cycles = 0;       // the robot's count under its profile
  std::uint64_t readout_ns = 0;  // measured: set_image, mean over the repeats
  std::uint64_t program_ns = 0;  // measured: the evaluation, mean over the repeats
};

// A decoded message: `type` says which member holds it.
struct Message {
  Type type = Type::Bye;
  bool authenticated = false;  // its tag was checked (Connection, on a keyed session)
  Hello hello;
  Ready ready;
  Frame frame;
  Answer answer;
  std::string error;
};

// Header checks: magic, version, a known type and a length within the limits
// (exact for the fixed-size messages). False with `err` naming the problem.
bool decode_header(const std::uint8_t* bytes, Header& out, Error& err);
// The payload of a checked header. Frame data points into `payload`.
bool decode_payload(const Header& h, const std::uint8_t* payload, Message& out, Error& err);
// Header, payload and tag (if flagged; not checked here) from one buffer
// (the fuzz target's entry point): false unless `n` is exactly one whole,
// valid message.
bool decode_message(const std::uint8_t* data, std::size_t n, Message& out, Error& err);

// Whole messages, header included and untagged (Connection tags what it
// sends on a keyed session), appended to `out`.
void encode_hello(const Hello& m, std::vector<std::uint8_t>& out);
void encode_ready(const Ready& m, std::vector<std::uint8_t>& out);
void encode_frame(std::uint32_t sequence, int width, int height, const std::uint8_t* gray, int stride,
                  std::vector<std::uint8_t>& out);
void encode_answer(const Answer& m, std::vector<std::uint8_t>& out);
void encode_bye(std::vector<std::uint8_t>& out);
void encode_error(std::string_view text, std::vector<std::uint8_t>& out);

}  // namespace korevo::hil
