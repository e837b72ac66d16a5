#include "engine/protocols/test_checkpoint.h"

#include <cstring>

#include "core/errors.h"
#include "engine/io/test_output.h"

#include "engine/io/checkpoint.h"

namespace shearlab::engine {

namespace {
void write_bytes(H5::Group& g, const std::string& name, const void* data, std::size_t size) {
  const hsize_t dims[1] = {size};
  H5::DataSpace space(1, dims);
  auto ds = g.createDataSet(name, H5::PredType::NATIVE_UINT8, space);
  if (size) ds.write(data, H5::PredType::NATIVE_UINT8);
}
std::vector<char> read_bytes(const H5::Group& g, const std::string& name) {
  auto ds = g.openDataSet(name);
  std::vector<char> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_UINT8);
  return v;
}
}  // namespace

void write_run_checkpoint(const std::filesystem::path& path, const RunCheckpointView& c) {
  const auto partial = std::filesystem::path(path.string() + ".partial");
  save_checkpoint(c.sim, partial.string());
  try {
    H5::H5File file(partial.string(), H5F_ACC_RDWR);
    auto g = file.createGroup("test_run");
    h5::write_attribute(g, "spec_hash", c.spec_hash);
    write_bytes(g, "state", c.state.data(), c.state.size());
    write_bytes(g, "tracker", &c.tracker, sizeof c.tracker);
    auto series = g.createGroup("series");
    write_series(series, c.rows);
    auto snaps = g.createGroup("snapshots");
    for (std::size_t i = 0; i < c.snapshots.size(); ++i) {
      auto s = snaps.createGroup(snapshot_name(i));
      write_snapshot(s, c.snapshots[i]);
    }
    h5::write_attribute(snaps, "count", static_cast<double>(c.snapshots.size()));
  } catch (const H5::Exception& e) {
    throw RuntimeError("cannot write checkpoint " + path.string() + ": " + e.getDetailMsg());
  }
  std::filesystem::rename(partial, path);
}

RunCheckpoint read_run_checkpoint(const std::filesystem::path& path) {
  RunCheckpoint c;
  c.sim = std::make_unique<Simulation>(load_checkpoint(path.string()));
  try {
    H5::H5File file(path.string(), H5F_ACC_RDONLY);
    auto g = file.openGroup("test_run");
    c.spec_hash = h5::read_string_attribute(g, "spec_hash");
    c.state = read_bytes(g, "state");
    const auto tracker = read_bytes(g, "tracker");
    if (tracker.size() != sizeof c.tracker) throw RuntimeError("checkpoint " + path.string() + ": tracker size differs");
    std::memcpy(&c.tracker, tracker.data(), sizeof c.tracker);
    c.rows = read_series(g.openGroup("series"));
    auto snaps = g.openGroup("snapshots");
    const auto count = static_cast<std::size_t>(h5::read_double_attribute(snaps, "count"));
    for (std::size_t i = 0; i < count; ++i) c.snapshots.push_back(read_snapshot(snaps.openGroup(snapshot_name(i))));
  } catch (const H5::Exception& e) {
    throw RuntimeError("cannot read checkpoint " + path.string() + ": " + e.getDetailMsg());
  }
  return c;
}

}  // namespace shearlab::engine
