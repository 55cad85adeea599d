// Writes one valid HIL message of each type into the folder given: the fuzz
// target's seed corpus.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "korevo/hil/protocol.hpp"

int main(int argc, char** argv) {
  using namespace korevo::hil;
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  auto save = [&](const char* name, const std::vector<std::uint8_t>& b) {
    std::ofstream(dir + "/" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  };
  std::vector<std::uint8_t> b;
  encode_hello({16, 12, 2, "(ROOT (CoGH IMAGE) 0.1)"}, b), save("hello", b), b.clear();
  encode_ready({400000000, 1, "korevo-robot 0.1 Linux armv5tel"}, b), save("ready", b), b.clear();
  std::vector<std::uint8_t> gray(16 * 12, 128);
  encode_frame(7, 16, 12, gray.data(), 16, b), save("frame", b), b.clear();
  encode_answer({7, AnswerStatus::Ok, 65536, -3000, 123456, 1000, 250000}, b), save("answer", b), b.clear();
  encode_bye(b), save("bye", b), b.clear();
  encode_error("program: 1:2: unknown primitive", b), save("error", b);
  return 0;
}
