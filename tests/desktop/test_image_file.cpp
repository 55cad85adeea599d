// Image files for `korevo eval`: PNG through libpng and PGM, raw YUV420
// frames by size; bad files are refused with the file named. The camera
// view's animated GIF, read back by giflib.
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <filesystem>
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

TEST(ImageFile, AnimationsKeepEveryFrameExactlyAndTheFrameRate) {
  const std::string path = ::testing::TempDir() + "camera.gif";
  std::filesystem::remove(path);
  const int w = 7, h = 5;
  std::vector<std::vector<std::uint8_t>> frames;
  for (int f = 0; f < 3; ++f) {
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(w) * h);
    for (int i = 0; i < w * h; ++i)
      frame[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((i * 37 + f * 101) % 256);
    frames.push_back(frame);
  }
  frames[2].assign(frames[2].size(), 255);  // the top gray level, and a flat frame
  frames[2][0] = 0;
  Error err;
  {
    GrayAnimation unfinished;
    ASSERT_TRUE(unfinished.open(path, w, h, 30, err)) << err.to_string();
    ASSERT_TRUE(unfinished.add_frame(frames[0].data(), err)) << err.to_string();
  }
  EXPECT_FALSE(std::filesystem::exists(path)) << "an unfinished animation left a file";
  for (const auto& entry : std::filesystem::directory_iterator(::testing::TempDir()))
    EXPECT_EQ(entry.path().filename().string().find("camera.gif.tmp"), std::string::npos) << entry.path();
  GrayAnimation animation;
  ASSERT_TRUE(animation.open(path, w, h, 30, err)) << err.to_string();
  for (const auto& frame : frames) ASSERT_TRUE(animation.add_frame(frame.data(), err)) << err.to_string();
  ASSERT_TRUE(animation.finish(err)) << err.to_string();
  EXPECT_EQ(animation.frames(), 3);

  int gif_error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &gif_error);
  ASSERT_NE(gif, nullptr) << GifErrorString(gif_error);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK) << GifErrorString(gif->Error);
  EXPECT_EQ(gif->SWidth, w);
  EXPECT_EQ(gif->SHeight, h);
  ASSERT_EQ(gif->ImageCount, 3);
  ASSERT_NE(gif->SColorMap, nullptr);
  ASSERT_EQ(gif->SColorMap->ColorCount, 256);
  int delays = 0;
  for (int f = 0; f < 3; ++f) {
    const SavedImage& image = gif->SavedImages[f];
    std::vector<std::uint8_t> shown;
    for (int i = 0; i < w * h; ++i) {
      const GifColorType c = gif->SColorMap->Colors[image.RasterBits[i]];
      EXPECT_TRUE(c.Red == c.Green && c.Green == c.Blue) << "frame " << f << " pixel " << i;
      shown.push_back(c.Red);
    }
    EXPECT_EQ(shown, frames[static_cast<std::size_t>(f)]) << "frame " << f;
    GraphicsControlBlock gcb;
    ASSERT_EQ(DGifSavedExtensionToGCB(gif, f, &gcb), GIF_OK);
    delays += gcb.DelayTime;
  }
  EXPECT_EQ(delays, 10) << "3 frames at 30 a second: 10 hundredths in all";
  DGifCloseFile(gif, &gif_error);

  GrayAnimation refused;
  EXPECT_FALSE(refused.open(path, 0, 120, 30, err));
  EXPECT_NE(err.to_string().find(path), std::string::npos) << err.to_string();
  EXPECT_FALSE(refused.add_frame(frames[0].data(), err));
}

TEST(ImageFile, ImagesAreWrittenOnlyInTheFormatsTheirNamesSay) {
  const GrayImage g = gradient(16, 8);
  Error err;
  const std::string jpeg = ::testing::TempDir() + "frame.jpg";
  EXPECT_FALSE(save_gray_png(jpeg, g, err));
  EXPECT_NE(err.to_string().find(".png or .pgm"), std::string::npos) << err.to_string();
  EXPECT_FALSE(std::filesystem::exists(jpeg));
}

}  // namespace
}  // namespace korevo::desktop
