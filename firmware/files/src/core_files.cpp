#include "korevo/files/core_files.hpp"

#include "korevo/core/program_text.hpp"
#include "korevo/files/file_read.hpp"

namespace korevo::files {

bool load_program_file(const std::string& path, Program& out, Error& err, std::string* text) {
  std::string read;
  if (!read_file_bounded(path, kMaxProgramFileBytes, "a program file", read, err)) return false;
  const bool ok = parse_program(read, out, err, path);
  if (text) *text = std::move(read);
  return ok;
}

bool read_gray_file(const std::string& path, int yuv_width, int yuv_height, GrayImage& out, Error& err) {
  std::string bytes;
  return read_file_bounded(path, std::size_t{16} << 20, "a gray image", bytes, err) &&
         parse_gray_file(bytes, path, yuv_width, yuv_height, out, err);
}

}  // namespace korevo::files
