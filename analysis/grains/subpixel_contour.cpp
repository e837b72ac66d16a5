#include "analysis/grains/subpixel_contour.h"

#include <array>

namespace shearlab::grains {

namespace {

// Edge ids of cell (i, j): top = H(i, j), bottom = H(i+1, j), left = V(i, j), right =
// V(i, j+1); H(i, j) = 2 (i w + j), V(i, j) = 2 (i w + j) + 1.
enum Side { kTop = 0, kRight = 1, kBottom = 2, kLeft = 3 };

// Segments per case (corner bits: 1 top-left, 2 top-right, 4 bottom-right, 8 bottom-left),
// for the two saddle cases the choice when the cell centre is outside.
constexpr std::array<std::array<int, 4>, 16> kSegments = {{
    {-1, -1, -1, -1},
    {kLeft, kTop, -1, -1},
    {kTop, kRight, -1, -1},
    {kLeft, kRight, -1, -1},
    {kRight, kBottom, -1, -1},
    {kLeft, kTop, kRight, kBottom},  // saddle: corners 0 and 2 apart
    {kTop, kBottom, -1, -1},
    {kLeft, kBottom, -1, -1},
    {kBottom, kLeft, -1, -1},
    {kTop, kBottom, -1, -1},
    {kTop, kRight, kBottom, kLeft},  // saddle: corners 1 and 3 apart
    {kRight, kBottom, -1, -1},
    {kRight, kLeft, -1, -1},
    {kTop, kRight, -1, -1},
    {kTop, kLeft, -1, -1},
    {-1, -1, -1, -1},
}};

}  // namespace

std::vector<Polygon> iso_contours(const cv::Mat1f& f, float level, Point2 origin) {
  const int h = f.rows, w = f.cols;
  std::vector<Polygon> loops;
  if (h < 2 || w < 2) return loops;
  const std::size_t n_edges = 2 * static_cast<std::size_t>(h) * w;
  std::vector<std::array<int, 2>> link(n_edges, {-1, -1});
  std::vector<Point2> point(n_edges);
  auto in = [&](int i, int j) { return f(i, j) > level; };
  auto edge_id = [&](int i, int j, int side) -> int {
    switch (side) {
      case kTop:
        return 2 * (i * w + j);
      case kBottom:
        return 2 * ((i + 1) * w + j);
      case kLeft:
        return 2 * (i * w + j) + 1;
      default:
        return 2 * (i * w + j + 1) + 1;
    }
  };
  auto crossing = [&](int i, int j, int side) {
    int i0 = i, j0 = j, i1 = i, j1 = j;
    if (side == kTop) j1 = j + 1;
    if (side == kBottom) {
      i0 = i1 = i + 1;
      j1 = j + 1;
    }
    if (side == kLeft) i1 = i + 1;
    if (side == kRight) {
      j0 = j1 = j + 1;
      i1 = i + 1;
    }
    const double v0 = f(i0, j0), v1 = f(i1, j1);
    const double t = (level - v0) / (v1 - v0);
    return Point2{origin.x + j0 + t * (j1 - j0), origin.y + i0 + t * (i1 - i0)};
  };
  auto connect = [&](int a, int b) {
    (link[a][0] < 0 ? link[a][0] : link[a][1]) = b;
    (link[b][0] < 0 ? link[b][0] : link[b][1]) = a;
  };
  for (int i = 0; i + 1 < h; ++i) {
    for (int j = 0; j + 1 < w; ++j) {
      int c = (in(i, j) ? 1 : 0) | (in(i, j + 1) ? 2 : 0) | (in(i + 1, j + 1) ? 4 : 0) |
              (in(i + 1, j) ? 8 : 0);
      if (c == 0 || c == 15) continue;
      std::array<int, 4> seg = kSegments[c];
      if (c == 5 || c == 10) {
        const float centre = (f(i, j) + f(i, j + 1) + f(i + 1, j + 1) + f(i + 1, j)) / 4;
        // Centre inside: the two inside corners are joined, so the cut goes around the
        // outside corners instead.
        if (centre > level) seg = kSegments[c == 5 ? 10 : 5];
      }
      for (int s = 0; s < 4 && seg[s] >= 0; s += 2) {
        const int a = edge_id(i, j, seg[s]), b = edge_id(i, j, seg[s + 1]);
        point[a] = crossing(i, j, seg[s]);
        point[b] = crossing(i, j, seg[s + 1]);
        connect(a, b);
      }
    }
  }
  std::vector<char> seen(n_edges, 0);
  for (std::size_t e = 0; e < n_edges; ++e) {
    if (seen[e] || link[e][0] < 0) continue;
    Polygon loop;
    int prev = -1, cur = static_cast<int>(e);
    while (cur >= 0 && !seen[cur]) {
      seen[cur] = 1;
      loop.push_back(point[cur]);
      const int next = link[cur][0] != prev ? link[cur][0] : link[cur][1];
      prev = cur;
      cur = next;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

Polygon largest_iso_contour(const cv::Mat1f& field, float level, Point2 origin) {
  Polygon best;
  double best_area = 0;
  for (auto& loop : iso_contours(field, level, origin)) {
    const double a = polygon_area(loop);
    if (a > best_area) {
      best_area = a;
      best = std::move(loop);
    }
  }
  return best;
}

}  // namespace shearlab::grains
