#include "analysis/grains/saturation_field.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace shearlab::grains {

cv::Mat1f saturation_field(const cv::Mat3b& bgr, double blur_sigma_px) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat1b s;
  cv::extractChannel(hsv, s, 1);
  cv::Mat1f f;
  s.convertTo(f, CV_32F, 1.0 / 255.0);
  if (blur_sigma_px > 0) {
    cv::GaussianBlur(f, f, cv::Size(0, 0), blur_sigma_px, blur_sigma_px, cv::BORDER_REPLICATE);
  }
  return f;
}

cv::Mat1f paper_contrast_field(const cv::Mat3b& bgr, const cv::Mat1b& background,
                               double blur_sigma_px) {
  const cv::Scalar paper =
      cv::countNonZero(background) > 0 ? cv::mean(bgr, background) : cv::Scalar(255, 255, 255);
  cv::Mat3f diff;
  bgr.convertTo(diff, CV_32F);
  diff -= cv::Scalar(paper[0], paper[1], paper[2]);
  cv::Mat1f f(bgr.size());
  for (int i = 0; i < f.rows; ++i) {
    const cv::Vec3f* d = diff.ptr<cv::Vec3f>(i);
    float* out = f.ptr<float>(i);
    for (int j = 0; j < f.cols; ++j) out[j] = std::sqrt(d[j].dot(d[j]));
  }
  if (blur_sigma_px > 0)
    cv::GaussianBlur(f, f, cv::Size(0, 0), blur_sigma_px, blur_sigma_px, cv::BORDER_REPLICATE);
  return f;
}

Threshold otsu_threshold(const cv::Mat1f& field) {
  constexpr int kBins = 256;
  std::array<double, kBins> hist{};
  for (int i = 0; i < field.rows; ++i) {
    const float* row = field.ptr<float>(i);
    for (int j = 0; j < field.cols; ++j) {
      const int b = std::clamp(static_cast<int>(row[j] * (kBins - 1) + 0.5f), 0, kBins - 1);
      hist[b] += 1;
    }
  }
  double total = 0, sum = 0;
  for (int b = 0; b < kBins; ++b) {
    total += hist[b];
    sum += b * hist[b];
  }
  double w0 = 0, sum0 = 0, best = -1;
  Threshold t;
  for (int b = 0; b + 1 < kBins; ++b) {  // class 0 = bins <= b
    w0 += hist[b];
    sum0 += b * hist[b];
    const double w1 = total - w0;
    if (w0 == 0 || w1 == 0) continue;
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      t.level = (b + 0.5) / (kBins - 1);
      t.background_mean = m0 / (kBins - 1);
      t.grain_mean = m1 / (kBins - 1);
    }
  }
  return t;
}

}  // namespace shearlab::grains
