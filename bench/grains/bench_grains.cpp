// The scan analysis on a 4000 x 3000 px synthetic scan with about 1000 grains, on one core
// (issue 6: under 10 s). The stages are timed too, and the saturation field (colour
// conversion and blur, the least any analysis does) is the in-run baseline that results
// are reported against (docs/performance.md).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "analysis/grains/grain_analysis.h"
#include "analysis/grains/synthetic_scan.h"

using namespace shearlab::grains;

namespace {
const SynthScan& scan() {
  static const SynthScan s = [] {
    SynthOptions o;
    o.width_px = 4000;
    o.height_px = 3000;
    o.n_grains = 1000;
    o.dpi = 1000;  // grains of 1 to 2 mm are 39 to 79 px across
    o.border_grains = 12;
    o.seed = 42;
    return synthesize_scan(o);
  }();
  return s;
}

AnalysisOptions options() {
  AnalysisOptions o;
  o.dpi = scan().dpi;
  return o;
}

void BM_SaturationField(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(saturation_field(scan().image, 1.0));
}

void BM_Segmentation(benchmark::State& state) {
  const cv::Mat1f field = saturation_field(scan().image, 1.0);
  SegmentationOptions so;
  so.level = otsu_threshold(field).level;
  for (auto _ : state) benchmark::DoNotOptimize(segment_grains(field, so));
}

void BM_AnalyzeScan(benchmark::State& state) {
  int measured = 0;
  for (auto _ : state) {
    const auto a = analyze_scan(scan().image, options(), "benchmark");
    measured = a.count(GrainStatus::measured);
  }
  state.counters["grains_drawn"] = double(scan().grains.size());
  state.counters["grains_measured"] = measured;
}

void BM_ReadPng(benchmark::State& state) {
  std::vector<uchar> png;
  cv::imencode(".png", scan().image, png);
  for (auto _ : state) benchmark::DoNotOptimize(cv::imdecode(png, cv::IMREAD_COLOR));
}
}  // namespace

BENCHMARK(BM_SaturationField)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Segmentation)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_AnalyzeScan)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_ReadPng)->Unit(benchmark::kMillisecond)->MinTime(1.0);

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, as the issue asks
  scan();                // synthesise the scan before any timing
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
