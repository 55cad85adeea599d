// Image files for `korevo eval`: PNG and PGM through OpenCV, raw YUV420
// frames by size; bad files are refused with the file named.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "korevo/core/yuv420.hpp"
#include "korevo/desktop/image_file.hpp"

namespace korevo::desktop {
namespace {

GrayImage gradient(int w, int h) {
  GrayImage g{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h)};
  for (int i = 0; i < w * h; ++i) g.pixels[i] = static_cast<std::uint8_t>((i * 7) % 256);
  return g;
}

TEST(ImageFile, PngAndPgmRoundTripExactly) {
  const GrayImage g = gradient(160, 120);
  for (const char* ext : {".png", ".pgm"}) {
    const std::string path = ::testing::TempDir() + "frame" + ext;
    Error err;
    ASSERT_TRUE(save_gray_png(path, g, err)) << err.to_string();
    GrayImage back;
    ASSERT_TRUE(load_gray_image(path, 160, 120, back, err)) << err.to_string();
    EXPECT_EQ(back.width, 160);
    EXPECT_EQ(back.height, 120);
    EXPECT_EQ(back.pixels, g.pixels) << ext;
  }
}

TEST(ImageFile, YuvFramesAreReadByTheirSize) {
  const std::string path = ::testing::TempDir() + "frame.yuv";
  std::vector<std::uint8_t> frame(yuv420_bytes(160, 120, 160), 128);
  for (int i = 0; i < 160 * 120; ++i) frame[i] = static_cast<std::uint8_t>(i % 251);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size()));
  GrayImage g;
  Error err;
  ASSERT_TRUE(load_gray_image(path, 160, 120, g, err)) << err.to_string();
  EXPECT_EQ(g.pixels.size(), 19200u);
  EXPECT_EQ(g.pixels[250], 250);
  EXPECT_EQ(g.pixels[251], 0);
  // The same bytes are not a 320x240 frame.
  EXPECT_FALSE(load_gray_image(path, 320, 240, g, err));
  EXPECT_NE(err.to_string().find("YUV420 frame has 115200 bytes"), std::string::npos) << err.to_string();
}

TEST(ImageFile, RefusesWhatIsNotAnImage) {
  const std::string path = ::testing::TempDir() + "not-an-image.png";
  std::ofstream(path) << "hello";
  GrayImage g;
  Error err;
  EXPECT_FALSE(load_gray_image(path, 160, 120, g, err));
  EXPECT_NE(err.to_string().find(path), std::string::npos) << err.to_string();
  EXPECT_FALSE(load_gray_image(::testing::TempDir() + "missing.pgm", 160, 120, g, err));
}

}  // namespace
}  // namespace korevo::desktop
