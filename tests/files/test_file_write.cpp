// The one output rule (korevo/files/file_write.hpp) on every kind of name a
// user may give: a new name, a file (with its mode), a symlink, a link to
// nothing, a folder, /dev/null, /dev/full, a FIFO, a socket; and a failed
// write or a refused check that leaves no temporary file behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "korevo/files/file_read.hpp"
#include "korevo/files/file_write.hpp"

namespace korevo {
namespace {

namespace fs = std::filesystem;

// A fresh folder of its own for each test.
class FileWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "korevo-write-" + std::to_string(::getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string read(const std::string& path) {
    std::string text;
    Error err;
    EXPECT_TRUE(files::read_file_bounded(path, 1 << 20, "a test file", text, err)) << err.to_string();
    return text;
  }
  static mode_t mode(const std::string& path) {
    struct stat st {};
    EXPECT_EQ(::lstat(path.c_str(), &st), 0) << path;
    return st.st_mode;
  }
  std::string dir_;
};

TEST_F(FileWrite, ANewNameIsWrittenWholeAndNothingElseIsLeft) {
  Error err;
  ASSERT_TRUE(files::write_file(at("new.txt"), "hello\n", err)) << err.to_string();
  EXPECT_EQ(read(at("new.txt")), "hello\n");
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(mode(at("new.txt")) & 0777, 0666 & ~mask);
  EXPECT_EQ(names(), std::vector<std::string>{"new.txt"});
}

TEST_F(FileWrite, AFileIsReplacedKeepingItsMode) {
  Error err;
  ASSERT_TRUE(files::write_file(at("private"), "old", err));
  ::chmod(at("private").c_str(), 0600);
  ASSERT_TRUE(files::write_file(at("private"), "new", err)) << err.to_string();
  EXPECT_EQ(read(at("private")), "new");
  EXPECT_EQ(mode(at("private")) & 07777, 0600u);
  // Read-only: root replaces it and keeps it read-only; anyone else is refused.
  ASSERT_TRUE(files::write_file(at("frozen"), "old", err));
  ::chmod(at("frozen").c_str(), 0444);
  if (::geteuid() == 0) {
    ASSERT_TRUE(files::write_file(at("frozen"), "new", err)) << err.to_string();
    EXPECT_EQ(read(at("frozen")), "new");
    EXPECT_EQ(mode(at("frozen")) & 07777, 0444u);
  } else {
    ASSERT_FALSE(files::write_file(at("frozen"), "new", err));
    EXPECT_NE(err.to_string().find("not writable (mode 0444)"), std::string::npos) << err.to_string();
    EXPECT_EQ(read(at("frozen")), "old");
  }
  EXPECT_EQ(names(), (std::vector<std::string>{"frozen", "private"}));
}

TEST_F(FileWrite, ASymlinkIsFollowedAndStaysALink) {
  Error err;
  fs::create_directories(at("elsewhere"));
  ASSERT_TRUE(files::write_file(at("elsewhere/target"), "old", err));
  fs::create_symlink("elsewhere/target", at("link"));
  ASSERT_TRUE(files::write_file(at("link"), "new", err)) << err.to_string();
  EXPECT_TRUE(S_ISLNK(mode(at("link"))));
  EXPECT_EQ(read(at("elsewhere/target")), "new");
  EXPECT_EQ(names(), (std::vector<std::string>{"elsewhere", "link"}));
  // A link to nothing is refused, and nothing is created.
  fs::create_symlink("missing", at("dangling"));
  ASSERT_FALSE(files::write_file(at("dangling"), "x", err));
  EXPECT_NE(err.to_string().find("dangling: a symlink to a missing file"), std::string::npos) << err.to_string();
  EXPECT_TRUE(S_ISLNK(mode(at("dangling"))));
  EXPECT_FALSE(fs::exists(at("missing")));
}

TEST_F(FileWrite, AFolderIsRefusedBeforeAnyDraft) {
  fs::create_directories(at("folder"));
  Error err;
  ASSERT_FALSE(files::write_file(at("folder"), "x", err));
  EXPECT_NE(err.to_string().find("folder: a folder, not a file"), std::string::npos) << err.to_string();
  EXPECT_EQ(names(), std::vector<std::string>{"folder"});
  EXPECT_TRUE(fs::is_empty(at("folder")));
}

TEST_F(FileWrite, DevicesAreWrittenIntoNotReplaced) {
  Error err;
  ASSERT_TRUE(files::write_file("/dev/null", "into the void\n", err)) << err.to_string();
  EXPECT_TRUE(S_ISCHR(mode("/dev/null")));
  // A full disk is reported, not swallowed.
  ASSERT_FALSE(files::write_file("/dev/full", "nowhere\n", err));
  EXPECT_NE(err.to_string().find("/dev/full: No space left on device"), std::string::npos) << err.to_string();
  EXPECT_TRUE(S_ISCHR(mode("/dev/full")));
}

TEST_F(FileWrite, AFifoIsWrittenIntoForItsReader) {
  ASSERT_EQ(::mkfifo(at("pipe").c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    std::FILE* f = std::fopen(at("pipe").c_str(), "rb");
    ASSERT_NE(f, nullptr);
    char b[64];
    for (std::size_t n; (n = std::fread(b, 1, sizeof b, f)) > 0;) got.append(b, n);
    std::fclose(f);
  });
  Error err;
  const std::string text(100000, 'k');  // more than the pipe's buffer
  ASSERT_TRUE(files::write_file(at("pipe"), text, err)) << err.to_string();
  reader.join();
  EXPECT_EQ(got, text);
  EXPECT_TRUE(S_ISFIFO(mode(at("pipe"))));
  EXPECT_EQ(names(), std::vector<std::string>{"pipe"});
}

TEST_F(FileWrite, ASocketIsConnectedToAndWrittenInto) {
  const int server = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(server, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  const std::string path = at("sock");
  ASSERT_LT(path.size(), sizeof a.sun_path);
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(server, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(server, 1), 0);
  std::string got;
  std::thread peer([&] {
    const int c = ::accept(server, nullptr, nullptr);
    ASSERT_GE(c, 0);
    char b[256];
    for (ssize_t n; (n = ::read(c, b, sizeof b)) > 0;) got.append(b, static_cast<std::size_t>(n));
    ::close(c);
  });
  Error err;
  ASSERT_TRUE(files::write_file(path, "to the socket\n", err)) << err.to_string();
  peer.join();
  ::close(server);
  EXPECT_EQ(got, "to the socket\n");
  EXPECT_TRUE(S_ISSOCK(mode(path)));
}

TEST_F(FileWrite, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  Error err;
  ASSERT_TRUE(files::write_file(at("kept"), "the good one", err));
  // A file-size limit makes the temporary's write fail as a full disk would.
  rlimit before{};
  ::getrlimit(RLIMIT_FSIZE, &before);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const bool written = files::write_file(at("kept"), std::string(5000, 'x'), err);
  ::setrlimit(RLIMIT_FSIZE, &before);
  ::signal(SIGXFSZ, old_handler);
  ASSERT_FALSE(written);
  EXPECT_NE(err.to_string().find("kept: File too large"), std::string::npos) << err.to_string();
  EXPECT_EQ(read(at("kept")), "the good one");
  EXPECT_EQ(names(), std::vector<std::string>{"kept"});
}

TEST_F(FileWrite, ARefusedCheckReplacesNothing) {
  Error err;
  ASSERT_TRUE(files::write_file(at("profile.toml"), "good", err));
  std::string seen;
  const files::WriteCheck refuse = [&](const std::string& draft, Error& why) {
    seen = read(draft);
    why = Error{draft, 3, 1, "does not load"};
    return false;
  };
  ASSERT_FALSE(files::write_file(at("profile.toml"), "bad", err, refuse));
  EXPECT_EQ(seen, "bad");
  EXPECT_NE(err.to_string().find("profile.toml: not written: "), std::string::npos) << err.to_string();
  EXPECT_EQ(read(at("profile.toml")), "good");
  EXPECT_EQ(names(), std::vector<std::string>{"profile.toml"});
  // A device with a check: checked in a draft elsewhere, then written into.
  bool checked = false;
  const files::WriteCheck accept = [&](const std::string& draft, Error&) { return checked = read(draft) == "ok"; };
  ASSERT_TRUE(files::write_file("/dev/null", "ok", err, accept)) << err.to_string();
  EXPECT_TRUE(checked);
}

TEST_F(FileWrite, AnInstalledDraftTakesTheNameAndIsGone) {
  Error err;
  const std::string draft = files::temporary_name(at("plot.png"));
  ASSERT_TRUE(files::write_file(draft, "PNG", err));
  ASSERT_TRUE(files::install_file(draft, at("plot.png"), err)) << err.to_string();
  EXPECT_EQ(read(at("plot.png")), "PNG");
  EXPECT_EQ(names(), std::vector<std::string>{"plot.png"});
  ASSERT_FALSE(files::install_file(at("no-draft"), at("other.png"), err));
  EXPECT_FALSE(fs::exists(at("other.png")));
}

}  // namespace
}  // namespace korevo
