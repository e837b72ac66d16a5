#include "engine/io/xdmf.h"

#include <fstream>

#include "core/errors.h"
#include "engine/io/test_output.h"

namespace shearlab::engine {

void write_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                const std::vector<Snapshot>& snapshots) {
  std::ofstream out(path);
  if (!out) throw RuntimeError("cannot write " + path.string());
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    const auto& s = snapshots[i];
    const auto n = s.particle_count();
    const std::string base = h5_name + ":/snapshots/" + snapshot_name(i) + "/particles/";
    auto item = [&](const std::string& name, std::size_t columns) {
      out << "     <DataItem Dimensions=\"" << n;
      if (columns > 1) out << " " << columns;
      out << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << base << name
          << "</DataItem>\n";
    };
    out << "   <Grid Name=\"snapshot_" << snapshot_name(i) << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << s.time_s << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n";
    item("position", 3);
    out << "    </Geometry>\n";
    for (const auto& [name, columns] :
         {std::pair<const char*, std::size_t>{"radius", 1}, {"velocity", 3}, {"rotation", 3}, {"mu_r", 1}}) {
      out << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << (columns == 1 ? "Scalar" : "Vector")
          << "\" Center=\"Node\">\n";
      item(name, columns);
      out << "    </Attribute>\n";
    }
    out << "    <Information Name=\"gamma\" Value=\"" << s.gamma << "\"/>\n"
        << "    <Information Name=\"cycle\" Value=\"" << s.cycle << "\"/>\n"
        << "   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
}

}  // namespace shearlab::engine
