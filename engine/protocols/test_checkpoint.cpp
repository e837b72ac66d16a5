#include "engine/protocols/test_checkpoint.h"

#include <cstring>

#include "core/errors.h"
#include "engine/io/test_output.h"

#include "engine/io/checkpoint.h"
#include "engine/io/output_folder.h"

namespace shearlab::engine {

namespace {
const std::string kGroup = io::kTestRunGroup;
}  // namespace

void write_run_checkpoint(const std::filesystem::path& path, const RunCheckpointView& c) {
  const auto partial = std::filesystem::path(path.string() + ".partial");
  save_checkpoint(c.sim, partial.string());
  {
    io::Hdf5File file(partial.string(), io::Hdf5File::Mode::append);
    file.ensure_group(kGroup);
    file.set_attribute(kGroup, "spec_hash", c.spec_hash);
    file.write(kGroup + "/state", reinterpret_cast<const std::uint8_t*>(c.state.data()),
               c.state.size());
    file.write(kGroup + "/tracker/n_liq", c.tracker.n_liq.data(), c.tracker.n_liq.size());
    // (with the count, since an empty window writes no rows)
    file.set_attribute(kGroup + "/tracker", "window_samples", static_cast<std::int64_t>(c.tracker.window_cycles.size()));
    if (!c.tracker.window_cycles.empty()) {
      file.write(kGroup + "/tracker/window_cycles", c.tracker.window_cycles);
      file.write(kGroup + "/tracker/window_gamma", c.tracker.window_gamma);
    }
    write_series(file, kGroup + "/series", c.rows);
    file.ensure_group(kGroup + "/snapshots");
    for (std::size_t i = 0; i < c.snapshots.size(); ++i)
      write_snapshot(file, kGroup + "/snapshots/" + snapshot_name(i), c.snapshots[i]);
    file.set_attribute(kGroup + "/snapshots", "count",
                       static_cast<std::int64_t>(c.snapshots.size()));
  }
  std::filesystem::rename(partial, path);
}

RunCheckpoint read_run_checkpoint(const std::filesystem::path& path) {
  RunCheckpoint c;
  c.sim = std::make_unique<Simulation>(load_checkpoint(path.string()));
  const io::Hdf5File file(path.string(), io::Hdf5File::Mode::read);
  c.spec_hash = file.attribute_string(kGroup, "spec_hash");
  std::vector<std::uint8_t> bytes;
  file.read(kGroup + "/state", bytes);
  c.state.assign(bytes.begin(), bytes.end());
  {
    std::vector<double> n_liq;
    if (!file.exists(kGroup + "/tracker/n_liq"))
      throw InputError(path.string(), kGroup + "/tracker",
                       "written by an older shearlab (a fixed window of 128 samples): remove the checkpoint to "
                       "start the test afresh");
    file.read(kGroup + "/tracker/n_liq", n_liq);
    const auto samples = file.attribute_int(kGroup + "/tracker", "window_samples");
    if (samples > 0) {
      file.read(kGroup + "/tracker/window_cycles", c.tracker.window_cycles);
      file.read(kGroup + "/tracker/window_gamma", c.tracker.window_gamma);
    }
    if (n_liq.size() != c.tracker.n_liq.size() || c.tracker.window_cycles.size() != static_cast<std::size_t>(samples) ||
        c.tracker.window_gamma.size() != c.tracker.window_cycles.size())
      throw InputError(path.string(), kGroup + "/tracker", "the liquefaction tracker's arrays are damaged");
    std::copy(n_liq.begin(), n_liq.end(), c.tracker.n_liq.begin());
  }
  c.rows = read_series(file, kGroup + "/series");
  const auto count = static_cast<std::size_t>(file.attribute_int(kGroup + "/snapshots", "count"));
  for (std::size_t i = 0; i < count; ++i)
    c.snapshots.push_back(read_snapshot(file, kGroup + "/snapshots/" + snapshot_name(i)));
  return c;
}

}  // namespace shearlab::engine
