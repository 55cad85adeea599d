// Readers bounded before they parse, and messages that quote at most a short,
// escaped excerpt: /dev/zero, a huge file, a PNG claiming 20000x20000
// pixels, a 1 MB identifier, control characters and broken UTF-8.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "korevo/eval/eval_session.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/core/program_text.hpp"
#include "korevo/core/text_excerpt.hpp"
#include "korevo/desktop/image_file.hpp"

namespace korevo {
namespace {

std::string temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(TextExcerpt, KeepsPrintableTextAndEscapesTheRest) {
  EXPECT_EQ(text_excerpt("FOO"), "FOO");
  EXPECT_EQ(text_excerpt(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(text_excerpt("\x1b[31mred"), "\\x1b[31mred");
  EXPECT_EQ(text_excerpt("caf\xc3\xa9"), "caf\xc3\xa9");  // well-formed UTF-8 stays
  EXPECT_EQ(text_excerpt("bad\xc3(x"), "bad\\xc3(x");     // a broken sequence does not
  EXPECT_EQ(text_excerpt("\xff\xfe"), "\\xff\\xfe");
  const std::string long_name(1 << 20, 'A');
  const std::string e = text_excerpt(long_name);
  EXPECT_EQ(e, std::string(40, 'A').append("... (1048576 bytes)"));
}

TEST(TextExcerpt, AMegabyteIdentifierCostsOneShortLine) {
  Program p;
  Error err;
  ASSERT_FALSE(parse_expression("(ROOT (" + std::string(1000000, 'X') + " 1) 2)", p, err));
  EXPECT_LT(err.to_string().size(), 120u) << err.to_string().substr(0, 200);
  EXPECT_NE(err.to_string().find("unknown primitive 'XXXX"), std::string::npos);
  EXPECT_NE(err.to_string().find("(1000000 bytes)"), std::string::npos);
  ASSERT_FALSE(parse_expression("(ROOT (CoGH IMAGE) \x1b]0;owned\x07)", p, err));
  EXPECT_EQ(err.to_string().find('\x1b'), std::string::npos) << err.to_string();
  EXPECT_NE(err.to_string().find("\\x1b"), std::string::npos) << err.to_string();
}

TEST(BoundedRead, DevZeroAndFilesOverTheLimitAreRefusedNotRead) {
  std::string text;
  Error err;
  ASSERT_FALSE(files::read_file_bounded("/dev/zero", 1 << 20, "a test file", text, err));
  EXPECT_NE(err.to_string().find("/dev/zero: a device, not a test file"), std::string::npos) << err.to_string();
  EXPECT_TRUE(text.empty());
  // A pipe that never ends is read up to the bound, then refused.
  std::FILE* endless = popen("yes", "r");
  ASSERT_NE(endless, nullptr);
  const std::string pipe = "/proc/self/fd/" + std::to_string(fileno(endless));
  ASSERT_FALSE(files::read_file_bounded(pipe, 1 << 20, "a test file", text, err));
  EXPECT_NE(err.to_string().find("larger than 1 MiB, the limit for a test file"), std::string::npos) << err.to_string();
  pclose(endless);
  const std::string path = temp("bounded.txt", std::string(1000, 'x'));
  EXPECT_TRUE(files::read_file_bounded(path, 1000, "a test file", text, err)) << err.to_string();
  EXPECT_EQ(text.size(), 1000u);
  EXPECT_FALSE(files::read_file_bounded(path, 999, "a test file", text, err));
  EXPECT_NE(err.to_string().find("larger than 999 bytes"), std::string::npos) << err.to_string();
  EXPECT_FALSE(files::read_file_bounded(path + ".missing", 10, "a test file", text, err));
  EXPECT_NE(err.to_string().find("cannot open: No such file"), std::string::npos) << err.to_string();
}

TEST(BoundedRead, AProgramListIsReadAsProgramFormatSays) {
  config::RobotSetup setup;
  Error ce;
  ASSERT_TRUE(config::load_setup(std::string(KOREVO_SOURCE_DIR "/configs/korebot.toml"), "", setup, ce))
      << ce.to_string();
  eval::EvalRequest req;
  GrayImage g;
  g.width = 8, g.height = 6;
  g.pixels.assign(48, 100);
  req.frames = {g};
  req.frame_names = {"frame"};
  std::FILE* sink = std::fopen("/dev/null", "w");
  Error err;
  req.list_path = temp("list.txt", "; comment\n\n(ROOT 1 2)\n   \n");
  EXPECT_FALSE(eval::run_eval(setup, req, sink, err));
  EXPECT_NE(err.to_string().find("list.txt:4:4: no program expression"), std::string::npos)
      << err.to_string();  // whitespace only: an error
  req.list_path = temp("list.txt", "; comment\n\n(ROOT 1 2)\n(ROOT (CoGH IMAGE) 0)\n");
  EXPECT_TRUE(eval::run_eval(setup, req, sink, err)) << err.to_string();
  req.list_path = "/dev/zero";
  EXPECT_FALSE(eval::run_eval(setup, req, sink, err));
  EXPECT_NE(err.to_string().find("a device, not a program list"), std::string::npos) << err.to_string();
  std::fclose(sink);
}

TEST(BoundedRead, APngIsSizedFromItsHeaderBeforeDecoding) {
  // A PNG signature and an IHDR claiming 20000x20000, and nothing else.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (const std::uint32_t v : {20000u, 20000u})
    for (int k = 3; k >= 0; --k) png += static_cast<char>(v >> (8 * k));
  png += std::string("\x08\0\0\0\0", 5);
  GrayImage g;
  Error err;
  EXPECT_FALSE(desktop::load_gray_image(temp("huge.png", png), 160, 120, g, err));
  EXPECT_NE(err.to_string().find("a PNG of 20000x20000 pixels (at most 4096x4096)"), std::string::npos)
      << err.to_string();
  EXPECT_FALSE(desktop::load_gray_image(temp("not.png", "GIF89a..."), 160, 120, g, err));
  EXPECT_NE(err.to_string().find("not a PNG"), std::string::npos) << err.to_string();
  ASSERT_TRUE(desktop::load_gray_image(std::string(KOREVO_SOURCE_DIR "/examples/line.pgm"), 160, 120, g, err))
      << err.to_string();
}

}  // namespace
}  // namespace korevo
