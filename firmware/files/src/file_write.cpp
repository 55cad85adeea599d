#include "korevo/files/file_write.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "korevo/files/file_read.hpp"

namespace korevo::files {
namespace {

bool fail(Error& err, const std::string& file, const std::string& why) {
  err = Error{file, 0, 0, why};
  return false;
}

std::string errno_text() { return std::strerror(errno); }

bool write_all(int fd, const std::string& text, int& error) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string octal_mode(mode_t m) {
  char b[8];
  std::snprintf(b, sizeof b, "%04o", static_cast<unsigned>(m & 07777));
  return b;
}

// What a name is now, and where its bytes go.
struct Target {
  enum Kind { File, Stream, Socket } kind = File;
  std::string path;  // the file itself: a symlink's target, resolved
  bool exists = false;
  struct stat st {};
};

bool resolve(const std::string& path, Target& t, Error& err) {
  t = Target{};
  t.path = path;
  struct stat ls {};
  if (path.empty()) return fail(err, path, "no file name");
  if (::lstat(path.c_str(), &ls) != 0) {
    if (errno == ENOENT) return true;  // a new name
    return fail(err, path, errno_text());
  }
  t.st = ls;
  if (S_ISLNK(ls.st_mode)) {
    if (::stat(path.c_str(), &t.st) != 0) {
      if (errno == ENOENT) return fail(err, path, "a symlink to a missing file: not followed, not replaced");
      return fail(err, path, "a symlink whose target cannot be reached: " + errno_text());
    }
  }
  if (S_ISDIR(t.st.st_mode)) return fail(err, path, "a folder, not a file");
  if (S_ISBLK(t.st.st_mode)) return fail(err, path, "a block device: korevo writes no disks");
  if (S_ISCHR(t.st.st_mode) || S_ISFIFO(t.st.st_mode)) {
    t.kind = Target::Stream;  // opened through the link: /dev/stdout reaches the pipe it names
    t.exists = true;
    return true;
  }
  if (S_ISSOCK(t.st.st_mode)) {
    t.kind = Target::Socket;
    t.exists = true;
    return true;
  }
  if (!S_ISREG(t.st.st_mode)) return fail(err, path, "neither a file, a device, a FIFO nor a socket");
  t.exists = true;
  if (S_ISLNK(ls.st_mode)) {
    char real[PATH_MAX];
    if (!::realpath(path.c_str(), real)) return fail(err, path, "a symlink that cannot be resolved: " + errno_text());
    t.path = real;
  }
  // Renaming over a file needs only the folder's permission: a file its
  // owner made read-only is refused, as the shell's '>' would.
  if (::access(t.path.c_str(), W_OK) != 0)
    return fail(err, path, "not writable (mode " + octal_mode(t.st.st_mode) + "): " + errno_text());
  return true;
}

// Opens a new temporary beside `path`, readable as a new file of this
// process would be (the umask applies), or as the file it replaces.
int open_temporary(const std::string& path, const Target& t, std::string& tmp, Error& err) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp = temporary_name(path);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      if (t.exists) {
        ::fchmod(fd, t.st.st_mode & 07777);
        if (::geteuid() == 0) (void)!::fchown(fd, t.st.st_uid, t.st.st_gid);
      }
      return fd;
    }
    if (errno != EEXIST) {
      fail(err, path, "cannot create its temporary " + tmp + ": " + errno_text());
      return -1;
    }
  }
  fail(err, path, "no free temporary name beside it");
  return -1;
}

bool write_regular(const Target& t, const std::string& shown, const std::string& text, const WriteCheck& check,
                   Error& err) {
  std::string tmp;
  const int fd = open_temporary(t.path, t, tmp, err);
  if (fd < 0) return false;
  int error = 0;
  bool ok = write_all(fd, text, error);
  if (ok && ::fsync(fd) != 0) ok = false, error = errno;
  if (::close(fd) != 0 && ok) ok = false, error = errno;
  if (!ok) {
    ::unlink(tmp.c_str());
    return fail(err, shown, std::strerror(error));
  }
  if (check) {
    Error why;
    if (!check(tmp, why)) {
      ::unlink(tmp.c_str());
      return fail(err, shown, "not written: " + why.to_string());
    }
  }
  if (std::rename(tmp.c_str(), t.path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    return fail(err, shown, why);
  }
  const int dfd = ::open(folder_of(t.path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {  // the rename itself reaches the disk
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

int open_socket(const std::string& path, Error& err) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path) {
    fail(err, path, "a socket whose name is too long to connect to");
    return -1;
  }
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  for (const int type : {SOCK_STREAM, SOCK_SEQPACKET}) {
    const int fd = ::socket(AF_UNIX, type | SOCK_CLOEXEC, 0);
    if (fd < 0) break;
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) return fd;
    const int e = errno;
    ::close(fd);
    if (e != EPROTOTYPE) {
      errno = e;
      break;
    }
  }
  fail(err, path, "a socket that takes no connection: " + errno_text());
  return -1;
}

bool write_stream(const Target& t, const std::string& text, const WriteCheck& check, Error& err) {
  if (check) {  // checked in a draft of its own first: a stream cannot be taken back
    char dir[] = "/tmp/korevo-draft-XXXXXX";
    if (!::mkdtemp(dir)) return fail(err, t.path, std::string("cannot make a draft in /tmp: ") + errno_text());
    const std::string draft = std::string(dir) + "/draft";
    Error why;
    bool accepted = write_file(draft, text, why);
    if (accepted) accepted = check(draft, why);
    ::unlink(draft.c_str());
    ::rmdir(dir);
    if (!accepted) return fail(err, t.path, "not written: " + why.to_string());
  }
  const int fd =
      t.kind == Target::Socket ? open_socket(t.path, err) : ::open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return t.kind == Target::Socket ? false : fail(err, t.path, errno_text());
  int error = 0;
  bool ok = write_all(fd, text, error);
  if (::close(fd) != 0 && ok) ok = false, error = errno;
  return ok || fail(err, t.path, std::strerror(error));
}

}  // namespace

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

bool write_file(const std::string& path, const std::string& text, Error& err, const WriteCheck& check) {
  Target t;
  if (!resolve(path, t, err)) return false;
  if (t.kind == Target::File) return write_regular(t, path, text, check, err);
  return write_stream(t, text, check, err);
}

bool install_file(const std::string& draft, const std::string& path, Error& err) {
  std::string text;
  const bool read = read_file_bounded(draft, std::size_t{1} << 30, "a draft", text, err);
  ::unlink(draft.c_str());
  if (!read) {
    err.file = path;
    return false;
  }
  return write_file(path, text, err);
}

}  // namespace korevo::files
