// Each matrix primitive against its OpenCV counterpart on a 160x120 8-bit
// camera-like image, one thread, in the same run; and whole random programs a
// second. Run: build/host/bench/korevo-bench (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "korevo/core/interpreter.hpp"
#include "korevo/core/kernels.hpp"
#include "korevo/evolve/generator.hpp"
#include "korevo/calibration/camera_like_frame.hpp"

namespace {

using namespace korevo;

constexpr int kW = 160, kH = 120, kN = kW * kH;

const cv::Mat& frame8() {
  static const std::vector<std::uint8_t> pixels = calibration::camera_like_frame(kW, kH, 7);
  static const cv::Mat m(kH, kW, CV_8UC1, const_cast<std::uint8_t*>(pixels.data()));
  return m;
}

const std::vector<Elem>& frame16() {
  static const std::vector<Elem> v = [] {
    std::vector<Elem> e(kN);
    for (int i = 0; i < kN; ++i) e[i] = frame8().data[i];
    return e;
  }();
  return v;
}

struct Ours {
  std::unique_ptr<kernels::FilterScratch> scratch = std::make_unique<kernels::FilterScratch>();
  std::vector<Elem> out = std::vector<Elem>(kN);
};

void set_single_thread() { cv::setNumThreads(1); }

template <kernels::Filter F>
void BM_korevo_filter(benchmark::State& st) {
  Ours o;
  const int k = static_cast<int>(st.range(0));
  for (auto _ : st) {
    kernels::filter(F, frame16().data(), kW, kH, k, o.out.data(), *o.scratch);
    benchmark::DoNotOptimize(o.out.data());
  }
}

void BM_opencv_median(benchmark::State& st) {
  set_single_thread();
  cv::Mat out;
  for (auto _ : st) cv::medianBlur(frame8(), out, static_cast<int>(st.range(0)));
}
void BM_opencv_max(benchmark::State& st) {
  set_single_thread();
  const int k = static_cast<int>(st.range(0));
  const cv::Mat kernel = cv::Mat::ones(k, k, CV_8U);
  cv::Mat out;
  for (auto _ : st) cv::dilate(frame8(), out, kernel, {-1, -1}, 1, cv::BORDER_REPLICATE);
}
void BM_opencv_min(benchmark::State& st) {
  set_single_thread();
  const int k = static_cast<int>(st.range(0));
  const cv::Mat kernel = cv::Mat::ones(k, k, CV_8U);
  cv::Mat out;
  for (auto _ : st) cv::erode(frame8(), out, kernel, {-1, -1}, 1, cv::BORDER_REPLICATE);
}
void BM_opencv_mean(benchmark::State& st) {
  set_single_thread();
  const int k = static_cast<int>(st.range(0));
  cv::Mat out;
  for (auto _ : st) cv::blur(frame8(), out, {k, k}, {-1, -1}, cv::BORDER_REPLICATE);
}
void BM_opencv_stdv(benchmark::State& st) {  // box sums of x and x^2, then sqrt
  set_single_thread();
  const int k = static_cast<int>(st.range(0));
  cv::Mat s1, s2, var, sd;
  for (auto _ : st) {
    cv::boxFilter(frame8(), s1, CV_32F, {k, k}, {-1, -1}, true, cv::BORDER_REPLICATE);
    cv::sqrBoxFilter(frame8(), s2, CV_32F, {k, k}, {-1, -1}, true, cv::BORDER_REPLICATE);
    cv::subtract(s2, s1.mul(s1), var);
    cv::sqrt(cv::max(var, 0), sd);
  }
}

void BM_korevo_conv(benchmark::State& st) {
  Ours o;
  const int k = static_cast<int>(st.range(0));
  std::int8_t coef[49];
  for (int i = 0; i < 49; ++i) coef[i] = static_cast<std::int8_t>((i * 7) % 33 - 16);
  for (auto _ : st) {
    kernels::convolve(frame16().data(), kW, kH, coef, k, o.out.data(), *o.scratch);
    benchmark::DoNotOptimize(o.out.data());
  }
}
void BM_opencv_conv(benchmark::State& st) {
  set_single_thread();
  const int k = static_cast<int>(st.range(0));
  cv::Mat kernel(k, k, CV_32F);
  for (int i = 0; i < k * k; ++i) kernel.at<float>(i / k, i % k) = static_cast<float>((i * 7) % 33 - 16) / 16.0f;
  cv::Mat out;
  for (auto _ : st) cv::filter2D(frame8(), out, CV_16S, kernel, {-1, -1}, 0, cv::BORDER_REPLICATE);
}

void BM_korevo_thresh(benchmark::State& st) {
  Ours o;
  for (auto _ : st) {
    kernels::threshold(frame16().data(), kN, 100 * kOne, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
void BM_opencv_thresh(benchmark::State& st) {
  set_single_thread();
  cv::Mat out;
  for (auto _ : st) cv::threshold(frame8(), out, 100, 255, cv::THRESH_BINARY);
}

void BM_korevo_cogh(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(kernels::center_of_gravity_h(frame16().data(), kW, kH));
}
void BM_korevo_cogv(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(kernels::center_of_gravity_v(frame16().data(), kW, kH));
}
void BM_opencv_moments(benchmark::State& st) {
  set_single_thread();
  for (auto _ : st) benchmark::DoNotOptimize(cv::moments(frame8(), false).m10);
}
void BM_korevo_mmean(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(kernels::matrix_mean(frame16().data(), kN));
}
void BM_opencv_mean_scalar(benchmark::State& st) {
  set_single_thread();
  for (auto _ : st) benchmark::DoNotOptimize(cv::mean(frame8())[0]);
}

template <kernels::Arith A>
void BM_korevo_arith(benchmark::State& st) {
  Ours o;
  std::vector<Elem> b(frame16());
  for (auto& e : b) e = static_cast<Elem>(e / 3 + 1);
  for (auto _ : st) {
    kernels::arith_mm(A, frame16().data(), b.data(), kN, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
// Matrix and scalar, on the camera-like frame: MUL by a gain of 89.4 (the
// host's 32-bit halves), and DIV of 230 by the frame (the host divides each
// of 0..255 once a call), the forms evolved programs are full of.
void BM_korevo_mul_scalar(benchmark::State& st) {
  Ours o;
  for (auto _ : st) {
    kernels::arith_ms(kernels::Arith::Mul, frame16().data(), 5859123, false, kN, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
// A fraction (|s| < 1) and a division by a scalar (the multiply by its
// reciprocal, also a fraction): the host's 16-bit route.
void BM_korevo_mul_fraction(benchmark::State& st) {
  Ours o;
  for (auto _ : st) {
    kernels::arith_ms(kernels::Arith::Mul, frame16().data(), 22938, false, kN, o.out.data());  // 0.35
    benchmark::DoNotOptimize(o.out.data());
  }
}
void BM_korevo_div_by_scalar(benchmark::State& st) {
  Ours o;
  for (auto _ : st) {
    kernels::arith_ms(kernels::Arith::Div, frame16().data(), 230 * kOne, false, kN, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
void BM_korevo_scalar_div(benchmark::State& st) {
  Ours o;
  for (auto _ : st) {
    kernels::arith_ms(kernels::Arith::Div, frame16().data(), 230 * kOne, true, kN, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
// DIV.MM's worst case on the host: quotients up to 2^15 (the frame times
// 128 over divisors 1 and 2), every block taking all 16 restoring steps.
void BM_korevo_div_large_quotients(benchmark::State& st) {
  Ours o;
  std::vector<Elem> a(frame16()), b(frame16());
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = static_cast<Elem>(a[i] * 128);
    b[i] = static_cast<Elem>(1 + (i & 1));
  }
  for (auto _ : st) {
    kernels::arith_mm(kernels::Arith::Div, a.data(), b.data(), kN, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
template <int Which>
void BM_opencv_arith(benchmark::State& st) {
  set_single_thread();
  cv::Mat a, b, out;
  frame8().convertTo(a, CV_16S);
  a.convertTo(b, CV_16S, 1.0 / 3, 1);
  for (auto _ : st) {
    if (Which == 0) cv::add(a, b, out);
    if (Which == 1) cv::subtract(a, b, out);
    if (Which == 2) cv::multiply(a, b, out);
    if (Which == 3) cv::divide(a, b, out);
  }
}

void BM_korevo_extract(benchmark::State& st) {
  Ours o;
  for (auto _ : st) {
    kernels::copy_window(frame16().data(), kW, 20, 60, 120, 60, o.out.data());
    benchmark::DoNotOptimize(o.out.data());
  }
}
void BM_opencv_extract(benchmark::State& st) {
  cv::Mat out;
  for (auto _ : st) frame8()(cv::Rect(20, 60, 120, 60)).copyTo(out);
}

// Whole programs: 200 ramped half-and-half programs (seed 1) on the frame.
void BM_korevo_random_programs(benchmark::State& st) {
  auto interp = std::make_unique<Interpreter>(CostProfile{});
  interp->set_image(frame8().data, kW, kH, kW);
  std::vector<std::unique_ptr<Program>> programs;
  Rng rng(1);
  evolve::GeneratorConfig cfg;
  for (int i = 0; i < 200; ++i) {
    programs.push_back(std::make_unique<Program>());
    evolve::ramped_program(rng, cfg, *programs.back());
  }
  for (auto _ : st)
    for (const auto& p : programs) benchmark::DoNotOptimize(interp->run(*p).omega);
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(programs.size()));
}

}  // namespace

BENCHMARK(BM_korevo_filter<kernels::Filter::Median>)->Name("MEDIAN/korevo")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_opencv_median)->Name("MEDIAN/opencv")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_korevo_filter<kernels::Filter::Max>)->Name("MAX/korevo")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_opencv_max)->Name("MAX/opencv")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_korevo_filter<kernels::Filter::Min>)->Name("MIN/korevo")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_opencv_min)->Name("MIN/opencv")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_korevo_filter<kernels::Filter::Mean>)->Name("MEAN/korevo")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_opencv_mean)->Name("MEAN/opencv")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_korevo_filter<kernels::Filter::Stdv>)->Name("STDV/korevo")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_opencv_stdv)->Name("STDV/opencv")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_korevo_conv)->Name("CONV/korevo")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_opencv_conv)->Name("CONV/opencv")->Arg(3)->Arg(5)->Arg(7);
BENCHMARK(BM_korevo_thresh)->Name("THRESH/korevo");
BENCHMARK(BM_opencv_thresh)->Name("THRESH/opencv");
BENCHMARK(BM_korevo_cogh)->Name("CoGH/korevo");
BENCHMARK(BM_korevo_cogv)->Name("CoGV/korevo");
BENCHMARK(BM_opencv_moments)->Name("CoG/opencv-moments");
BENCHMARK(BM_korevo_mmean)->Name("MMEAN/korevo");
BENCHMARK(BM_opencv_mean_scalar)->Name("MMEAN/opencv");
BENCHMARK(BM_korevo_arith<kernels::Arith::Add>)->Name("ADD.MM/korevo");
BENCHMARK(BM_opencv_arith<0>)->Name("ADD.MM/opencv");
BENCHMARK(BM_korevo_arith<kernels::Arith::Sub>)->Name("SUB.MM/korevo");
BENCHMARK(BM_opencv_arith<1>)->Name("SUB.MM/opencv");
BENCHMARK(BM_korevo_arith<kernels::Arith::Mul>)->Name("MUL.MM/korevo");
BENCHMARK(BM_opencv_arith<2>)->Name("MUL.MM/opencv");
BENCHMARK(BM_korevo_arith<kernels::Arith::Div>)->Name("DIV.MM/korevo");
BENCHMARK(BM_opencv_arith<3>)->Name("DIV.MM/opencv");
BENCHMARK(BM_korevo_div_large_quotients)->Name("DIV.MM/korevo-large-quotients");
BENCHMARK(BM_korevo_mul_scalar)->Name("MUL.MS/korevo");
BENCHMARK(BM_korevo_mul_fraction)->Name("MUL.MS/korevo-fraction");
BENCHMARK(BM_korevo_div_by_scalar)->Name("DIV.MS/korevo");
BENCHMARK(BM_korevo_scalar_div)->Name("DIV.SM/korevo");
BENCHMARK(BM_korevo_extract)->Name("EXTRACT/korevo");
BENCHMARK(BM_opencv_extract)->Name("EXTRACT/opencv");
BENCHMARK(BM_korevo_random_programs)->Name("programs/korevo-200-random");

BENCHMARK_MAIN();
