#include "io/xdmf_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace stribeck {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPositions = "/particles/all/position/value";
constexpr const char* kTimes = "/particles/all/position/time";
constexpr const char* kRadius = "/particles/all/radius/value";

// Closes an HDF5 identifier on every path out, including the throws.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0) close(id);
  }
};

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), file_(open(path), H5Fclose) {}

  std::vector<hsize_t> shape(const char* dataset) const {
    Handle ds(H5Dopen2(file_.id, dataset, H5P_DEFAULT), H5Dclose);
    if (ds.id < 0) fail("no dataset", dataset);
    Handle space(H5Dget_space(ds.id), H5Sclose);
    const int rank = space.id < 0 ? -1 : H5Sget_simple_extent_ndims(space.id);
    if (rank < 0) fail("cannot read the shape of", dataset);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
    return dims;
  }

  std::vector<double> doubles(const char* dataset) const {
    const std::vector<hsize_t> dims = shape(dataset);
    if (dims.size() != 1) fail("expected a one-dimensional dataset", dataset);
    std::vector<double> values(dims[0]);
    Handle ds(H5Dopen2(file_.id, dataset, H5P_DEFAULT), H5Dclose);
    if (!values.empty() && H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail("cannot read", dataset);
    return values;
  }

  [[noreturn]] void fail(const std::string& what, const std::string& object) const {
    throw std::runtime_error("XDMF for " + path_ + ": " + what + " '" + object + "'");
  }

 private:
  static hid_t open(const std::string& path) {
    const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw std::runtime_error("XDMF for " + path + ": cannot open it as an HDF5 file");
    return id;
  }

  std::string path_;
  Handle file_;
};

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

void write_particles_xdmf(const std::string& h5_path, const std::string& xdmf_path) {
  hsize_t frames = 0, n = 0;
  std::vector<double> times;
  {
    // Silence HDF5's own error printing for missing datasets: the exceptions say it in one line.
    H5E_auto2_t func;
    void* data;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    try {
      const Reader in(h5_path);
      const std::vector<hsize_t> shape = in.shape(kPositions);
      if (shape.size() != 3 || shape[2] != 3) in.fail("expected shape [frames][N][3] of", kPositions);
      const std::vector<hsize_t> radius = in.shape(kRadius);
      if (radius.size() != 1 || radius[0] != shape[1]) in.fail("expected N radii in", kRadius);
      times = in.doubles(kTimes);
      // A run stopped between the appends of one frame leaves value one row longer than time.
      frames = std::min<hsize_t>(shape[0], times.size());
      n = shape[1];
    } catch (...) {
      H5Eset_auto2(H5E_DEFAULT, func, data);
      throw;
    }
    H5Eset_auto2(H5E_DEFAULT, func, data);
  }

  const fs::path h5(h5_path), xdmf(xdmf_path);
  const std::string href = xml_escaped(
      (h5.parent_path() == xdmf.parent_path() ? h5.filename() : fs::absolute(h5)).string());
  const std::string N = std::to_string(n), F = std::to_string(frames);

  if (frames == 0) throw std::runtime_error("XDMF for " + h5_path + ": no position frames to describe");

  // XDMF 3 as VTK's Xdmf3 readers take it, ParaView's default for .xdmf: they skip arrays behind an
  // ItemType="HyperSlab" item (their type is unknown before reading), so each frame selects its slab in the
  // heavy-data path itself (file:dataset|start:stride:count:dataspace), and they make cells of a Polyvertex
  // only from explicit connectivity. The connectivity is written once and included by later frames.
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!-- Particle snapshots of " << href << ", written by stribeck, for ParaView's Xdmf3 readers. Glyph them\n"
    << "     with Sphere, Scale Array radius and Scale Factor 1 to see the particles at their size. -->\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (hsize_t f = 0; f < frames; ++f) {
    x << "      <Grid Name=\"frame " << f << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << number(times[f]) << "\"/>\n";
    if (f == 0) {
      x << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << N << "\" NodesPerElement=\"1\">\n"
        << "          <DataItem Dimensions=\"" << N << "\" NumberType=\"Int\" Format=\"XML\">";
      for (hsize_t i = 0; i < n; ++i) x << (i ? " " : "") << i;
      x << "</DataItem>\n"
        << "        </Topology>\n";
    } else {
      x << "        <xi:include xpointer=\"element(/1/1/1/1/2)\"/>\n";  // frame 0's Topology
    }
    x << "        <Geometry GeometryType=\"XYZ\">\n"
      << "          <DataItem Dimensions=\"" << N << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << href
      << ":" << kPositions << "|" << f << " 0 0:1 1 1:1 " << N << " 3:" << F << " " << N << " 3</DataItem>\n"
      << "        </Geometry>\n"
      << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "          <DataItem Dimensions=\"" << N << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << href
      << ":" << kRadius << "</DataItem>\n"
      << "        </Attribute>\n"
      << "      </Grid>\n";
  }
  x << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";

  const std::string tmp = xdmf_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << x.str();
    out.close();
    if (!out) throw std::runtime_error("XDMF: cannot write '" + tmp + "'");
  }
  std::error_code ec;
  fs::rename(tmp, xdmf_path, ec);
  if (ec) throw std::runtime_error("XDMF: cannot rename '" + tmp + "' to '" + xdmf_path + "' (" + ec.message() + ")");
}

}  // namespace stribeck
