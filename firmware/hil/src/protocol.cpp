#include "korevo/hil/protocol.hpp"

#include <algorithm>
#include <cstring>

namespace korevo::hil {
namespace {

constexpr std::uint8_t kMagic[4] = {'K', 'V', 'H', 'L'};
constexpr std::size_t kAnswerBytes = 40;

// Little-endian fields, byte by byte: the same bytes on every host.
struct Writer {
  std::vector<std::uint8_t>& out;
  void u8(std::uint8_t v) { out.push_back(v); }
  void u16(std::uint16_t v) { u8(static_cast<std::uint8_t>(v)), u8(static_cast<std::uint8_t>(v >> 8)); }
  void u32(std::uint32_t v) { u16(static_cast<std::uint16_t>(v)), u16(static_cast<std::uint16_t>(v >> 16)); }
  void u64(std::uint64_t v) { u32(static_cast<std::uint32_t>(v)), u32(static_cast<std::uint32_t>(v >> 32)); }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::uint8_t u8() { return *p++; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | u8() << 8);
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    return lo | std::uint32_t{u16()} << 16;
  }
  std::uint64_t u64() {
    const std::uint64_t lo = u32();
    return lo | std::uint64_t{u32()} << 32;
  }
};

// Starts a message of `type`; the length is patched by finish().
std::size_t begin(Writer& w, Type type) {
  w.bytes(kMagic, 4);
  w.u16(kVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u8(0);  // flags: Connection sets kFlagTagged when it appends a tag
  const std::size_t at = w.out.size();
  w.u32(0);
  return at;
}
void finish(Writer& w, std::size_t length_at) {
  const std::uint32_t n = static_cast<std::uint32_t>(w.out.size() - length_at - 4);
  for (int k = 0; k < 4; ++k) w.out[length_at + k] = static_cast<std::uint8_t>(n >> (8 * k));
}

bool fail(Error& err, std::string text) {
  err = Error{"", 0, 0, std::move(text)};
  return false;
}

bool has_nul(const std::uint8_t* p, std::size_t n) { return std::memchr(p, 0, n) != nullptr; }

}  // namespace

const char* type_name(Type t) {
  switch (t) {
    case Type::Hello:
      return "Hello";
    case Type::Ready:
      return "Ready";
    case Type::Frame:
      return "Frame";
    case Type::Answer:
      return "Answer";
    case Type::Bye:
      return "Bye";
    case Type::Error:
      return "Error";
  }
  return "?";
}

bool decode_header(const std::uint8_t* bytes, Header& out, Error& err) {
  if (std::memcmp(bytes, kMagic, 4) != 0) return fail(err, "not a korevo HIL message (bad magic)");
  Reader r{bytes + 4};
  out.version = r.u16();
  const std::uint8_t type = r.u8(), flags = r.u8();
  out.length = r.u32();
  if (out.version != kVersion)
    return fail(err,
                "protocol version " + std::to_string(out.version) + ", this side speaks " + std::to_string(kVersion));
  if (type < 1 || type > 6) return fail(err, "unknown message type " + std::to_string(type));
  if (flags & ~kFlagTagged) return fail(err, "unknown flags " + std::to_string(flags));
  out.type = static_cast<Type>(type);
  out.tagged = (flags & kFlagTagged) != 0;
  std::size_t lo = 0, hi = 0;
  switch (out.type) {
    case Type::Hello:
      lo = 28, hi = 28 + kMaxProgramBytes;
      break;
    case Type::Ready:
      lo = 32, hi = 32 + kMaxTextBytes;
      break;
    case Type::Frame:
      lo = 9, hi = 8 + std::size_t{kMaxPixels};
      break;
    case Type::Answer:
      lo = hi = kAnswerBytes;
      break;
    case Type::Bye:
      lo = hi = 0;
      break;
    case Type::Error:
      lo = 4, hi = 4 + kMaxTextBytes;
      break;
  }
  if (out.length < lo || out.length > hi)
    return fail(err, std::string(type_name(out.type)) + " of " + std::to_string(out.length) + " bytes (allowed " +
                         std::to_string(lo) + " to " + std::to_string(hi) + ")");
  return true;
}

bool decode_payload(const Header& h, const std::uint8_t* payload, Message& out, Error& err) {
  Reader r{payload};
  out.type = h.type;
  const std::string what = type_name(h.type);
  switch (h.type) {
    case Type::Hello: {
      Hello& m = out.hello;
      m.width = r.u16(), m.height = r.u16(), m.repeats = r.u16();
      const std::uint16_t reserved = r.u16();
      for (std::uint8_t& b : m.nonce) b = r.u8();
      const std::uint32_t n = r.u32();
      if (reserved != 0) return fail(err, "Hello: reserved field not 0");
      if (m.width < 1 || m.width > kMaxWidth || m.height < 1 || m.height > kMaxHeight)
        return fail(err, "Hello: image " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                             " outside 1x1 to " + std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight));
      if (m.repeats < 1 || m.repeats > kMaxRepeats)
        return fail(err,
                    "Hello: repeats " + std::to_string(m.repeats) + " outside 1 to " + std::to_string(kMaxRepeats));
      if (std::size_t{n} + 28 != h.length) return fail(err, "Hello: program length disagrees with the message's");
      if (has_nul(r.p, n)) return fail(err, "Hello: program text holds a NUL byte");
      m.program.assign(reinterpret_cast<const char*>(r.p), n);
      return true;
    }
    case Type::Ready: {
      Ready& m = out.ready;
      m.cpu_hz = static_cast<std::int32_t>(r.u32());
      m.clock_resolution_ns = r.u32();
      m.frame_budget_ms = r.u32();
      for (std::uint8_t& b : m.nonce) b = r.u8();
      const std::uint16_t n = r.u16(), reserved = r.u16();
      if (reserved != 0) return fail(err, "Ready: reserved field not 0");
      if (m.cpu_hz < 1'000'000) return fail(err, "Ready: cpu_hz " + std::to_string(m.cpu_hz) + " below 1 MHz");
      if (m.frame_budget_ms < 1) return fail(err, "Ready: a frame budget of 0 ms");
      if (std::size_t{n} + 32 != h.length) return fail(err, "Ready: text length disagrees with the message's");
      if (has_nul(r.p, n)) return fail(err, "Ready: text holds a NUL byte");
      m.robot.assign(reinterpret_cast<const char*>(r.p), n);
      return true;
    }
    case Type::Frame: {
      Frame& m = out.frame;
      m.sequence = r.u32(), m.width = r.u16(), m.height = r.u16();
      if (m.width < 1 || m.width > kMaxWidth || m.height < 1 || m.height > kMaxHeight)
        return fail(err, "Frame: image " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                             " outside the interpreter's limits");
      if (8 + std::size_t{m.width} * m.height != h.length)
        return fail(err, "Frame: " + std::to_string(h.length - 8) + " bytes for a " + std::to_string(m.width) + "x" +
                             std::to_string(m.height) + " image");
      m.gray = r.p;
      return true;
    }
    case Type::Answer: {
      Answer& m = out.answer;
      m.sequence = r.u32();
      const std::uint8_t status = r.u8();
      const std::uint8_t pad[3] = {r.u8(), r.u8(), r.u8()};
      m.omega_q16 = static_cast<std::int32_t>(r.u32());
      m.v_q16 = static_cast<std::int32_t>(r.u32());
      m.cycles = static_cast<std::int64_t>(r.u64());
      m.readout_ns = r.u64();
      m.program_ns = r.u64();
      if (status > 2 || pad[0] || pad[1] || pad[2]) return fail(err, "Answer: bad status or padding");
      m.status = static_cast<AnswerStatus>(status);
      if (m.cycles < 0 || m.readout_ns > (std::uint64_t{1} << 40) || m.program_ns > (std::uint64_t{1} << 40))
        return fail(err, "Answer: cycles or times out of range");
      return true;
    }
    case Type::Bye:
      return true;
    case Type::Error: {
      const std::uint16_t n = r.u16(), reserved = r.u16();
      if (reserved != 0) return fail(err, "Error: reserved field not 0");
      if (std::size_t{n} + 4 != h.length) return fail(err, "Error: text length disagrees with the message's");
      out.error.assign(reinterpret_cast<const char*>(r.p), n);
      for (char& c : out.error)
        if (static_cast<unsigned char>(c) < 32) c = ' ';  // printed as it came: no control characters
      return true;
    }
  }
  return fail(err, what + ": unknown");
}

bool decode_message(const std::uint8_t* data, std::size_t n, Message& out, Error& err) {
  if (n < kHeaderBytes) return fail(err, "shorter than a header");
  Header h;
  if (!decode_header(data, h, err)) return false;
  if (n - kHeaderBytes != h.length + (h.tagged ? kTagBytes : 0))
    return fail(err, "length field disagrees with the bytes received");
  return decode_payload(h, data + kHeaderBytes, out, err);
}

void encode_hello(const Hello& m, std::vector<std::uint8_t>& out) {
  Writer w{out};
  const std::size_t at = begin(w, Type::Hello);
  w.u16(m.width), w.u16(m.height), w.u16(m.repeats), w.u16(0);
  w.bytes(m.nonce.data(), m.nonce.size());
  w.u32(static_cast<std::uint32_t>(m.program.size()));
  w.bytes(m.program.data(), m.program.size());
  finish(w, at);
}

void encode_ready(const Ready& m, std::vector<std::uint8_t>& out) {
  Writer w{out};
  const std::size_t at = begin(w, Type::Ready);
  const std::size_t n = std::min(m.robot.size(), kMaxTextBytes);
  w.u32(static_cast<std::uint32_t>(m.cpu_hz)), w.u32(m.clock_resolution_ns), w.u32(m.frame_budget_ms);
  w.bytes(m.nonce.data(), m.nonce.size());
  w.u16(static_cast<std::uint16_t>(n)), w.u16(0);
  w.bytes(m.robot.data(), n);
  finish(w, at);
}

void encode_frame(std::uint32_t sequence, int width, int height, const std::uint8_t* gray, int stride,
                  std::vector<std::uint8_t>& out) {
  Writer w{out};
  const std::size_t at = begin(w, Type::Frame);
  w.u32(sequence), w.u16(static_cast<std::uint16_t>(width)), w.u16(static_cast<std::uint16_t>(height));
  for (int y = 0; y < height; ++y) w.bytes(gray + static_cast<std::ptrdiff_t>(y) * stride, width);
  finish(w, at);
}

void encode_answer(const Answer& m, std::vector<std::uint8_t>& out) {
  Writer w{out};
  const std::size_t at = begin(w, Type::Answer);
  w.u32(m.sequence), w.u8(static_cast<std::uint8_t>(m.status)), w.u8(0), w.u8(0), w.u8(0);
  w.u32(static_cast<std::uint32_t>(m.omega_q16)), w.u32(static_cast<std::uint32_t>(m.v_q16));
  w.u64(static_cast<std::uint64_t>(m.cycles)), w.u64(m.readout_ns), w.u64(m.program_ns);
  finish(w, at);
}

void encode_bye(std::vector<std::uint8_t>& out) {
  Writer w{out};
  finish(w, begin(w, Type::Bye));
}

void encode_error(std::string_view text, std::vector<std::uint8_t>& out) {
  Writer w{out};
  const std::size_t at = begin(w, Type::Error);
  const std::size_t n = std::min(text.size(), kMaxTextBytes);
  w.u16(static_cast<std::uint16_t>(n)), w.u16(0);
  w.bytes(text.data(), n);
  finish(w, at);
}

}  // namespace korevo::hil
