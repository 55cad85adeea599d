#include "korevo/files/file_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace korevo::files {
namespace {

bool fail(Error& err, const std::string& file, const std::string& why) {
  err = Error{file, 0, 0, why};
  return false;
}

}  // namespace

bool write_file_atomically(const std::string& path, const std::string& text, Error& err) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail(err, tmp, std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      return fail(err, tmp, why);
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  if (::close(fd) != 0 || !synced) {
    const std::string why = std::strerror(synced ? errno : sync_errno);
    std::remove(tmp.c_str());
    return fail(err, tmp, why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return fail(err, path, std::strerror(errno));
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {  // the rename itself reaches the disk
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

}  // namespace korevo::files
