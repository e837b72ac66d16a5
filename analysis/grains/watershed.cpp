#include "analysis/grains/watershed.h"

#include <algorithm>
#include <numeric>
#include <queue>
#include <tuple>

namespace shearlab::grains {

namespace {
constexpr int kDi[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
constexpr int kDj[8] = {-1, 0, 1, -1, 1, -1, 0, 1};

int find_root(std::vector<int>& parent, int p) {
  while (parent[p] != p) {
    parent[p] = parent[parent[p]];
    p = parent[p];
  }
  return p;
}
}  // namespace

std::vector<int> distance_maxima(const cv::Mat1f& dist, const cv::Mat1b& mask,
                                 const MarkerOptions& options) {
  const int h = dist.rows, w = dist.cols;
  const auto* d = dist.ptr<float>(0);
  const auto* m = mask.ptr<unsigned char>(0);
  std::vector<int> order;
  for (int p = 0; p < h * w; ++p)
    if (m[p]) order.push_back(p);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return d[a] > d[b] || (d[a] == d[b] && a < b); });
  std::vector<int> parent(static_cast<std::size_t>(h) * w, -1);
  std::vector<int> peak(static_cast<std::size_t>(h) * w, -1);  // valid at roots
  std::vector<int> markers;
  auto higher = [&](int a, int b) { return d[a] > d[b] || (d[a] == d[b] && a < b); };
  for (int p : order) {
    parent[p] = p;
    peak[p] = p;
    const int i = p / w, j = p % w;
    for (int k = 0; k < 8; ++k) {
      const int ii = i + kDi[k], jj = j + kDj[k];
      if (ii < 0 || jj < 0 || ii >= h || jj >= w) continue;
      const int q = ii * w + jj;
      if (parent[q] < 0) continue;  // background or not yet flooded
      int rp = find_root(parent, p), rq = find_root(parent, q);
      if (rp == rq) continue;
      if (higher(peak[rp], peak[rq])) std::swap(rp, rq);  // rp: the lower peak
      const double height = d[peak[rp]];
      const double dynamic = height - d[p];
      if (dynamic >= std::max(options.h_px, options.h_relative * height))
        markers.push_back(peak[rp]);
      parent[rp] = rq;
    }
  }
  for (int p : order)  // the highest maximum of every region
    if (parent[p] == p) markers.push_back(peak[p]);
  std::sort(markers.begin(), markers.end());
  return markers;
}

cv::Mat1i flood_from_markers(const cv::Mat1f& dist, const cv::Mat1b& mask,
                             const std::vector<int>& markers) {
  const int h = dist.rows, w = dist.cols;
  cv::Mat1i labels(h, w, 0);
  auto* lab = labels.ptr<int>(0);
  const auto* d = dist.ptr<float>(0);
  const auto* m = mask.ptr<unsigned char>(0);
  // (distance, -arrival, pixel): the highest distance first, then the earliest arrival.
  using Entry = std::tuple<float, long, int>;
  std::priority_queue<Entry> queue;
  long arrival = 0;
  for (std::size_t k = 0; k < markers.size(); ++k) {
    lab[markers[k]] = static_cast<int>(k) + 1;
    queue.emplace(d[markers[k]], -arrival++, markers[k]);
  }
  while (!queue.empty()) {
    const int p = std::get<2>(queue.top());
    queue.pop();
    const int i = p / w, j = p % w;
    for (int k = 0; k < 8; ++k) {
      const int ii = i + kDi[k], jj = j + kDj[k];
      if (ii < 0 || jj < 0 || ii >= h || jj >= w) continue;
      const int q = ii * w + jj;
      if (!m[q] || lab[q]) continue;
      lab[q] = lab[p];
      queue.emplace(d[q], -arrival++, q);
    }
  }
  return labels;
}

}  // namespace shearlab::grains
