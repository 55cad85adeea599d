// libFuzzer target: the HIL decoder must refuse or accept any bytes without
// reading past them, and whatever it accepts must encode back to the same
// bytes (so nothing is silently reinterpreted).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "korevo/hil/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace korevo::hil;
  // An exact-size copy, so the address sanitizer sees any read past the end.
  std::vector<std::uint8_t> bytes(data, data + size);
  Message m;
  korevo::Error err;
  if (!decode_message(bytes.data(), bytes.size(), m, err)) {
    if (err.message.empty()) std::abort();  // every refusal says why
    return 0;
  }
  std::vector<std::uint8_t> again;
  switch (m.type) {
    case Type::Hello:
      encode_hello(m.hello, again);
      break;
    case Type::Ready:
      encode_ready(m.ready, again);
      break;
    case Type::Frame:
      encode_frame(m.frame.sequence, m.frame.width, m.frame.height, m.frame.gray, m.frame.width, again);
      break;
    case Type::Answer:
      encode_answer(m.answer, again);
      break;
    case Type::Bye:
      encode_bye(again);
      break;
    case Type::Error:
      return 0;  // control characters are replaced on decoding
  }
  // A tagged message encodes back to its bytes without the flag and the tag.
  std::vector<std::uint8_t> untagged = bytes;
  if (untagged[7] & kFlagTagged) {
    untagged[7] &= static_cast<std::uint8_t>(~kFlagTagged);
    untagged.resize(untagged.size() - kTagBytes);
  }
  if (again != untagged) std::abort();
  return 0;
}
