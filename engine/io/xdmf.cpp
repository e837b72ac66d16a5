#include "engine/io/xdmf.h"

#include <limits>
#include <sstream>

#include "engine/io/output_file.h"

namespace shearlab::engine {

void write_xdmf(const std::filesystem::path& path, const std::string& h5_name, const std::string& collection,
                const std::vector<XdmfFrame>& frames) {
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"" << collection << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfFrame& f : frames) {
    auto item = [&](const std::string& dataset, std::size_t columns, bool integer) {
      out << "     <DataItem Dimensions=\"" << f.particles;
      if (columns > 1) out << " " << columns;
      out << "\" NumberType=\"" << (integer ? "Int" : "Float") << "\" Precision=\"8\" Format=\"HDF\">" << h5_name
          << ":" << dataset << "</DataItem>\n";
    };
    out << "   <Grid Name=\"" << f.name << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << f.time_s << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << f.particles << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n";
    item(f.position, 3, false);
    out << "    </Geometry>\n";
    for (const XdmfAttribute& a : f.attributes) {
      out << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << (a.columns == 1 ? "Scalar" : "Vector")
          << "\" Center=\"Node\">\n";
      item(a.dataset, a.columns, a.integer);
      out << "    </Attribute>\n";
    }
    for (const auto& [name, value] : f.information)
      out << "    <Information Name=\"" << name << "\" Value=\"" << value << "\"/>\n";
    out << "   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  io::OutputFile file(path);
  file.write(out.str());
  file.commit();
}

}  // namespace shearlab::engine
