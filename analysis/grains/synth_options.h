#pragma once
// What a synthetic scan is made of, free of OpenCV types (the command line fills it).
#include <cstdint>

namespace shearlab::grains {

struct SynthOptions {
  int width_px = 1600;
  int height_px = 1200;
  int n_grains = 120;  // aimed at; fewer when they do not fit
  double dpi = 600;
  double d_min_mm = 1.0;  // equivalent diameters, uniform in [d_min, d_max]
  double d_max_mm = 2.0;
  double cluster_fraction = 0.4;  // chance that a placement is a cluster of 2..max_cluster
  int max_cluster = 5;            // grains in a cluster, 2..5
  double ellipse_fraction = 0.2;  // the rest are angular polygons
  int border_grains = 4;          // grains cut by the image border (to be excluded)
  double min_gap_px = 6;          // between clusters
  std::uint64_t seed = 1;
  double noise_sigma = 2.0;
};
void validate(const SynthOptions& options);

}  // namespace shearlab::grains
