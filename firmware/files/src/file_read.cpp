#include "korevo/files/file_read.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace korevo::files {

bool read_file_bounded(const std::string& path, std::size_t max_bytes, const char* what, std::string& out, Error& err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    err = Error{path, 0, 0, std::string("cannot open: ") + std::strerror(errno)};
    return false;
  }
  // A device (/dev/zero, /dev/urandom, a disk) is never one of korevo's
  // files; pipes are, and are read up to the bound.
  struct stat st {};
  if (::fstat(::fileno(f), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))) {
    std::fclose(f);
    err = Error{path, 0, 0, std::string("a device, not ") + what};
    return false;
  }
  out.clear();
  char chunk[1 << 16];
  bool over = false;
  while (!over) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f);
    if (n == 0) break;
    over = out.size() + n > max_bytes;
    out.append(chunk, over ? max_bytes + 1 - out.size() : n);
  }
  const bool failed = std::ferror(f) != 0;
  const int read_errno = errno;
  std::fclose(f);
  if (failed) {
    err = Error{path, 0, 0, std::string("cannot read: ") + std::strerror(read_errno)};
    return false;
  }
  if (over) {
    const std::size_t mib = max_bytes >> 20;
    err = Error{path, 0, 0,
                "larger than " + (mib > 0 ? std::to_string(mib) + " MiB" : std::to_string(max_bytes) + " bytes") +
                    ", the limit for " + what};
    out.clear();
    return false;
  }
  return true;
}

}  // namespace korevo::files
