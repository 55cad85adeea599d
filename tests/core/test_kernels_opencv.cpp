// Every matrix primitive against an independent oracle from OpenCV, on random
// and line-like 8-bit images. Exact where the semantics match; where OpenCV
// rounds differently the comparison says so and allows one gray level.
#include <gtest/gtest.h>

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/kernels.hpp"
#include "test_support.hpp"

namespace korevo {
namespace {

using test::TestRng;

// Test images: uniform noise, and camera-like line images.
std::vector<cv::Mat> images() {
  std::vector<cv::Mat> out;
  TestRng rng(21);
  for (int i = 0; i < 3; ++i) {
    cv::Mat m(120, 160, CV_8UC1);
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng.range(0, 255));
    out.push_back(m);
    std::vector<std::uint8_t> line = test::line_image(rng, 160, 120);
    out.push_back(cv::Mat(120, 160, CV_8UC1, line.data()).clone());
  }
  cv::Mat odd(17, 23, CV_8UC1);
  for (int y = 0; y < odd.rows; ++y)
    for (int x = 0; x < odd.cols; ++x) odd.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng.range(0, 255));
  out.push_back(odd);
  return out;
}

std::vector<Elem> to_elems(const cv::Mat& m8) {
  std::vector<Elem> v(m8.total());
  for (int y = 0; y < m8.rows; ++y)
    for (int x = 0; x < m8.cols; ++x) v[y * m8.cols + x] = m8.at<std::uint8_t>(y, x);
  return v;
}

// Largest |ours - oracle| over the image; oracle given as CV_32S or CV_64F.
double max_diff(const std::vector<Elem>& ours, const cv::Mat& oracle) {
  cv::Mat o;
  oracle.convertTo(o, CV_64F);
  double worst = 0;
  for (int y = 0; y < o.rows; ++y)
    for (int x = 0; x < o.cols; ++x) worst = std::max(worst, std::abs(ours[y * o.cols + x] - o.at<double>(y, x)));
  return worst;
}

class OpenCvOracle : public ::testing::Test {
 protected:
  std::unique_ptr<kernels::FilterScratch> scratch = std::make_unique<kernels::FilterScratch>();
  std::vector<cv::Mat> imgs = images();

  std::vector<Elem> run_filter(kernels::Filter f, const cv::Mat& m8, int k) {
    const std::vector<Elem> in = to_elems(m8);
    std::vector<Elem> out(in.size());
    kernels::filter(f, in.data(), m8.cols, m8.rows, k, out.data(), *scratch);
    return out;
  }
};

TEST_F(OpenCvOracle, MedianMatchesMedianBlurExactly) {
  // medianBlur replicates borders, as MEDIAN does.
  for (const cv::Mat& m : imgs)
    for (int k : {3, 5, 7}) {
      cv::Mat o;
      cv::medianBlur(m, o, k);
      EXPECT_EQ(max_diff(run_filter(kernels::Filter::Median, m, k), o), 0) << "k=" << k;
    }
}

TEST_F(OpenCvOracle, MaxAndMinMatchDilateAndErodeExactly) {
  for (const cv::Mat& m : imgs)
    for (int k : {3, 5, 7}) {
      const cv::Mat kernel = cv::Mat::ones(k, k, CV_8U);
      cv::Mat d, e;
      cv::dilate(m, d, kernel, {-1, -1}, 1, cv::BORDER_REPLICATE);
      cv::erode(m, e, kernel, {-1, -1}, 1, cv::BORDER_REPLICATE);
      EXPECT_EQ(max_diff(run_filter(kernels::Filter::Max, m, k), d), 0) << "k=" << k;
      EXPECT_EQ(max_diff(run_filter(kernels::Filter::Min, m, k), e), 0) << "k=" << k;
    }
}

TEST_F(OpenCvOracle, MeanMatchesBoxFilter) {
  for (const cv::Mat& m : imgs)
    for (int k : {3, 5, 7}) {
      const std::vector<Elem> ours = run_filter(kernels::Filter::Mean, m, k);
      // Exact: floor(sum / n + 1/2) of OpenCV's unnormalised box sum.
      cv::Mat sum;
      cv::boxFilter(m, sum, CV_32S, {k, k}, {-1, -1}, false, cv::BORDER_REPLICATE);
      cv::Mat want(sum.size(), CV_32S);
      const int n = k * k;
      for (int y = 0; y < sum.rows; ++y)
        for (int x = 0; x < sum.cols; ++x) want.at<int>(y, x) = (2 * sum.at<int>(y, x) + n) / (2 * n);
      EXPECT_EQ(max_diff(ours, want), 0) << "k=" << k;
      // cv::blur rounds its 8-bit result its own way (ties to even in fixed
      // point): within one gray level.
      cv::Mat b;
      cv::blur(m, b, {k, k}, {-1, -1}, cv::BORDER_REPLICATE);
      EXPECT_LE(max_diff(ours, b), 1) << "k=" << k;
    }
}

TEST_F(OpenCvOracle, StdvMatchesTheBoxFilteredVariance) {
  for (const cv::Mat& m : imgs)
    for (int k : {3, 5, 7}) {
      const std::vector<Elem> ours = run_filter(kernels::Filter::Stdv, m, k);
      cv::Mat s1, s2;
      cv::boxFilter(m, s1, CV_64F, {k, k}, {-1, -1}, false, cv::BORDER_REPLICATE);
      cv::sqrBoxFilter(m, s2, CV_64F, {k, k}, {-1, -1}, false, cv::BORDER_REPLICATE);
      const double n = k * k;
      cv::Mat sd(m.size(), CV_64F);
      for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x) {
          const double var = (n * s2.at<double>(y, x) - s1.at<double>(y, x) * s1.at<double>(y, x)) / (n * n);
          sd.at<double>(y, x) = std::floor(std::sqrt(std::max(var, 0.0)) + 0.5);
        }
      EXPECT_EQ(max_diff(ours, sd), 0) << "k=" << k;
    }
}

TEST_F(OpenCvOracle, ConvMatchesFilter2D) {
  TestRng rng(5);
  for (const cv::Mat& m : imgs)
    for (int k : {3, 5, 7}) {
      std::int8_t coef[49];
      cv::Mat kernel(k, k, CV_32F);
      for (int i = 0; i < k * k; ++i) {
        coef[i] = static_cast<std::int8_t>(rng.range(-16, 16));
        kernel.at<float>(i / k, i % k) = coef[i] / 16.0f;
      }
      const std::vector<Elem> in = to_elems(m);
      std::vector<Elem> ours(in.size());
      kernels::convolve(in.data(), m.cols, m.rows, coef, k, ours.data(), *scratch);
      cv::Mat f, o;
      m.convertTo(f, CV_32F);
      cv::filter2D(f, o, CV_32F, kernel, {-1, -1}, 0, cv::BORDER_REPLICATE);  // correlation, like CONV
      cv::Mat want(o.size(), CV_64F);
      for (int y = 0; y < o.rows; ++y)
        for (int x = 0; x < o.cols; ++x)
          want.at<double>(y, x) = std::clamp(std::floor(o.at<float>(y, x) + 0.5), -32768.0, 32767.0);
      EXPECT_EQ(max_diff(ours, want), 0) << "k=" << k;  // sixteenths of 8-bit sums are exact in float
    }
}

TEST_F(OpenCvOracle, ThreshMatchesThresholdBinary) {
  for (const cv::Mat& m : imgs)
    for (double t : {0.0, 59.0, 60.5, 127.0, 254.0}) {
      const std::vector<Elem> in = to_elems(m);
      std::vector<Elem> ours(in.size());
      kernels::threshold(in.data(), static_cast<int>(in.size()), static_cast<Fixed>(t * kOne), ours.data());
      cv::Mat o;
      cv::threshold(m, o, t, 255, cv::THRESH_BINARY);
      EXPECT_EQ(max_diff(ours, o), 0) << "t=" << t;
    }
}

TEST_F(OpenCvOracle, ReductionsMatchMomentsAndMean) {
  for (const cv::Mat& m : imgs) {
    const std::vector<Elem> in = to_elems(m);
    const cv::Moments mo = cv::moments(m, false);
    const double cx = mo.m10 / mo.m00, cy = mo.m01 / mo.m00;
    const double want_h = (2 * cx - (m.cols - 1)) / (m.cols - 1);
    const double want_v = (2 * cy - (m.rows - 1)) / (m.rows - 1);
    // One unit of the last place: ours rounds the exact ratio once.
    EXPECT_NEAR(kernels::center_of_gravity_h(in.data(), m.cols, m.rows) / double(kOne), want_h, 1.0 / kOne);
    EXPECT_NEAR(kernels::center_of_gravity_v(in.data(), m.cols, m.rows) / double(kOne), want_v, 1.0 / kOne);
    EXPECT_NEAR(kernels::matrix_mean(in.data(), static_cast<int>(in.size())) / double(kOne), cv::mean(m)[0],
                1.0 / kOne);
  }
}

TEST_F(OpenCvOracle, ArithmeticMatchesSaturatingOpenCv) {
  TestRng rng(8);
  cv::Mat a(120, 160, CV_16S), b(120, 160, CV_16S);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      a.at<short>(y, x) = static_cast<short>(rng.range(-32768, 32767));
      b.at<short>(y, x) = static_cast<short>(rng.range(-300, 300));
    }
  const int n = 160 * 120;
  std::vector<Elem> ours(n);
  const Elem* pa = a.ptr<Elem>();
  const Elem* pb = b.ptr<Elem>();
  cv::Mat o;
  kernels::arith_mm(kernels::Arith::Add, pa, pb, n, ours.data());
  cv::add(a, b, o);
  EXPECT_EQ(max_diff(ours, o), 0);
  kernels::arith_mm(kernels::Arith::Sub, pa, pb, n, ours.data());
  cv::subtract(a, b, o);
  EXPECT_EQ(max_diff(ours, o), 0);
  kernels::arith_mm(kernels::Arith::Mul, pa, pb, n, ours.data());
  cv::multiply(a, b, o);
  EXPECT_EQ(max_diff(ours, o), 0);
  // cv::divide rounds ties to even and gives 0 for a zero divisor; ours
  // rounds ties away from zero and gives 1 (protected): compare elsewhere.
  kernels::arith_mm(kernels::Arith::Div, pa, pb, n, ours.data());
  cv::divide(a, b, o);
  int compared = 0;
  for (int i = 0; i < n; ++i) {
    const int den = pb[i];
    if (den == 0) {
      EXPECT_EQ(ours[i], 1);
      continue;
    }
    if ((2 * pa[i]) % den == 0 && pa[i] % den != 0) continue;  // a tie
    ASSERT_EQ(ours[i], o.ptr<short>()[i]) << pa[i] << "/" << den;
    ++compared;
  }
  EXPECT_GT(compared, n / 2);
}

TEST_F(OpenCvOracle, ExtractMatchesARegionOfInterest) {
  auto interp = std::make_unique<Interpreter>(test::counting_profile());
  const cv::Mat& m = imgs[1];
  ASSERT_TRUE(interp->set_image(m.data, m.cols, m.rows, static_cast<int>(m.step)));
  // x0 = round(0.25 * (160 - 80)) = 20, y0 = round(1 * (120 - 30)) = 90.
  const EvalResult r = interp->run(*test::program("(ROOT (MMEAN (EXTRACT IMAGE 0.25 1 0.5 0.25)) 0)"));
  const double want = cv::mean(m(cv::Rect(20, 90, 80, 30)))[0];
  EXPECT_NEAR(r.omega / double(kOne), want, 1.0 / kOne);
}

}  // namespace
}  // namespace korevo
