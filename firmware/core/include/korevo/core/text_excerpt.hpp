#pragma once
// What a message may quote of untrusted text: at most `max_chars`
// characters, printable ASCII and well-formed UTF-8 as they are, every other
// byte (NUL, ESC, other controls, broken UTF-8) as \xNN, and a longer text
// cut with "... (N bytes)". So no input reaches a terminal raw, and a 1 MB
// identifier costs a line. Standard library only.
#include <cstddef>
#include <string>
#include <string_view>

namespace korevo {

inline std::string text_excerpt(std::string_view text, std::size_t max_chars = 40) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  std::size_t i = 0, chars = 0;
  while (i < text.size() && chars < max_chars) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    // The length of a well-formed UTF-8 sequence starting here, or 0.
    std::size_t n = 0;
    if (c >= 0x20 && c < 0x7f)
      n = 1;
    else if (c >= 0xc2 && c <= 0xdf)
      n = 2;
    else if (c >= 0xe0 && c <= 0xef)
      n = 3;
    else if (c >= 0xf0 && c <= 0xf4)
      n = 4;
    for (std::size_t k = 1; k < n; ++k)
      if (i + k >= text.size() || (static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) n = 0;
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
      ++i;
    }
    ++chars;
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace korevo
