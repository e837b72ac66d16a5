#include "engine/io/test_xdmf.h"

#include "engine/io/test_output.h"
#include "engine/io/xdmf.h"

namespace shearlab::engine {

void write_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                const std::vector<Snapshot>& snapshots) {
  std::vector<XdmfFrame> frames;
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    const Snapshot& s = snapshots[i];
    const std::string base = "/snapshots/" + snapshot_name(i) + "/particles/";
    XdmfFrame f;
    f.name = "snapshot_" + snapshot_name(i);
    f.time_s = s.time_s;
    f.particles = s.particle_count();
    f.position = base + "position";
    for (const auto& [name, columns] :
         {std::pair<const char*, std::size_t>{"radius", 1}, {"velocity", 3}, {"rotation", 3}, {"mu_r", 1}})
      f.attributes.push_back({name, base + name, columns, false});
    f.information = {{"gamma", s.gamma}, {"cycle", s.cycle}};
    frames.push_back(std::move(f));
  }
  write_xdmf(path, h5_name, "snapshots", frames);
}

}  // namespace shearlab::engine
