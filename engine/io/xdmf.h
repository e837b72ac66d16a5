#pragma once
// XDMF 3 sidecars (scene.xmf, test.xmf) beside an HDF5 file, so that ParaView opens its
// particle frames as a time series of point clouds with their attributes.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace shearlab::engine {

// One attribute of the particles: an HDF5 dataset of n values (columns 1) or n x 3.
struct XdmfAttribute {
  std::string name;
  std::string dataset;  // absolute path in the HDF5 file
  std::size_t columns = 1;
  bool integer = false;  // int64 rather than float64
};

struct XdmfFrame {
  std::string name;  // of the frame's grid
  double time_s = 0.0;
  std::size_t particles = 0;
  std::string position;  // dataset of the n x 3 positions
  std::vector<XdmfAttribute> attributes;
  std::vector<std::pair<std::string, double>> information;  // e.g. gamma and cycle of a snapshot
};

// Writes the temporal collection `collection` of `frames` to `path`; `h5_name` is the HDF5 file's name
// relative to the sidecar. Numbers keep every digit (max_digits10), so a frame's time is the
// HDF5 attribute's bit for bit. Throws RuntimeError naming the file if it cannot be written.
void write_xdmf(const std::filesystem::path& path, const std::string& h5_name, const std::string& collection,
                const std::vector<XdmfFrame>& frames);

}  // namespace shearlab::engine
