#include "app/scan_table.hpp"

#include <hdf5.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace stribeck {
namespace {

namespace fs = std::filesystem;

constexpr const char* kObservables[] = {"eta_r/total",      "eta_r/hydrodynamic", "eta_r/contact",
                                        "eta_r/noncontact", "N1", "N2", "microstructure/contact_number",
                                        "microstructure/sliding_fraction", "velocity/reversal_fraction",
                                        "shear_rate"};  // the measured mean rate: the abscissa under stress control
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------------------------------------------
// The table: one column set, written as CSV and as HDF5 (one dataset per column, named as the CSV header; a
// name with slashes such as eta_r/total/mean lands in groups).

struct Column {
  enum Kind { integer, real, text };
  Column(Kind k, std::string n) : kind(k), name(std::move(n)) {}
  Kind kind;
  std::string name;
  std::vector<long long> integers;  // missing: -1 in HDF5, empty in CSV
  std::vector<bool> present;
  std::vector<double> reals;        // missing: NaN, empty in CSV
  std::vector<std::string> texts;
};

std::string shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

double number_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return kNaN;
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : kNaN;  // NaN was written as null
}

std::vector<Column> table_columns(const ScanFile& scan, const std::vector<Point>& points) {
  std::vector<Column> cols;
  auto text = [&](const std::string& name) -> Column& { return cols.emplace_back(Column::text, name); };
  auto real = [&](const std::string& name) -> Column& { return cols.emplace_back(Column::real, name); };

  Column& names = text("point");
  for (const Point& p : points) names.texts.push_back(p.spec->name);
  // The case comes first among the varied columns, as it varies slowest; readers take the columns between
  // point and status as the varied ones (tools/flow_curve_table.py).
  if (!scan.cases.empty()) {
    Column& cases = text("case");
    for (const Point& p : points) cases.texts.push_back(p.spec->case_name);
  }
  for (std::size_t k = 0; k < scan.varied_keys.size(); ++k) {
    const ScanColumnKind kind = scan.kinds[k];
    Column& c = cols.emplace_back(kind == ScanColumnKind::integer ? Column::integer
                                  : kind == ScanColumnKind::real  ? Column::real
                                                                  : Column::text,
                                  scan.varied_keys[k]);
    for (const Point& p : points) {
      const ScanValue& v = p.spec->values[k];
      c.integers.push_back(static_cast<long long>(v.number));
      c.present.push_back(true);
      c.reals.push_back(v.number);
      c.texts.push_back(v.label);
    }
  }
  Column& status = text("status");
  for (const Point& p : points) status.texts.push_back(p.status);
  for (const char* obs : kObservables)
    for (const char* what : {"mean", "error"}) {
      Column& c = real(std::string(obs) + "/" + what);
      for (const Point& p : points) c.reals.push_back(number_at(p.summary, {"averages", obs, what}));
    }
  auto count = [&](const std::string& name) {
    Column& c = cols.emplace_back(Column::integer, name);
    for (const Point& p : points) {
      const double s = number_at(p.summary, {name.c_str()});
      c.present.push_back(!std::isnan(s));
      c.integers.push_back(std::isnan(s) ? -1 : static_cast<long long>(s));
    }
  };
  count("steps");
  // The stiffness sweep's figures (docs/performance.md §6.4): steps per strain and how many were redone.
  Column& per_strain = real("steps_per_unit_strain");
  for (const Point& p : points) per_strain.reals.push_back(number_at(p.summary, {"steps_per_unit_strain"}));
  count("step_retries");
  // The stability criterion's figure (overlap below h_r), which the interval means of max_overlap understate.
  Column& worst = real("worst_overlap");
  for (const Point& p : points) worst.reals.push_back(number_at(p.summary, {"worst_overlap", "value"}));
  Column& wall = real("seconds/wall");
  for (const Point& p : points) wall.reals.push_back(number_at(p.summary, {"seconds", "wall"}));
  Column& message = text("message");
  for (const Point& p : points) message.texts.push_back(p.message);
  return cols;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? "\"\"" : std::string(1, ch == '\n' || ch == '\r' ? ' ' : ch);
  return out + "\"";
}

void write_csv(const std::string& path, const std::vector<Column>& cols, std::size_t rows) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (std::size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << csv_cell(cols[c].name);
  out << "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const Column& col = cols[c];
      std::string cell;
      if (col.kind == Column::integer && col.present[r]) cell = std::to_string(col.integers[r]);
      if (col.kind == Column::real && !std::isnan(col.reals[r])) cell = shortest(col.reals[r]);
      if (col.kind == Column::text) cell = col.texts[r];
      out << (c ? "," : "") << csv_cell(cell);
    }
    out << "\n";
  }
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  H5(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  ~H5() {
    if (id >= 0) close(id);
  }
};

void write_h5(const std::string& path, const ScanFile& scan, const std::vector<Column>& cols, std::size_t rows) {
  const H5 file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (file.id < 0) throw std::runtime_error("cannot create " + path);
  const H5 lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  const H5 str(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(str.id, H5T_VARIABLE);
  H5Tset_cset(str.id, H5T_CSET_UTF8);
  auto strings = [](const std::vector<std::string>& v) {
    std::vector<const char*> p;
    for (const auto& s : v) p.push_back(s.c_str());
    return p;
  };

  const hsize_t n = rows;
  const H5 space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  for (const Column& c : cols) {
    const hid_t file_type = c.kind == Column::integer ? H5T_STD_I64LE
                            : c.kind == Column::real  ? H5T_IEEE_F64LE
                                                      : str.id;
    const H5 ds(H5Dcreate2(file.id, c.name.c_str(), file_type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    herr_t ok = -1;
    if (ds.id >= 0 && c.kind == Column::integer)
      ok = H5Dwrite(ds.id, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.integers.data());
    if (ds.id >= 0 && c.kind == Column::real)
      ok = H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.reals.data());
    if (ds.id >= 0 && c.kind == Column::text) {
      const auto p = strings(c.texts);
      ok = H5Dwrite(ds.id, str.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
    }
    if (ok < 0) throw std::runtime_error("cannot write " + path + ":/" + c.name);
  }

  auto attribute = [&](const char* name, const std::vector<std::string>& values, bool scalar) {
    const hsize_t len = values.size();
    // An empty list (a scan of cases alone varies no key) is an attribute with a null dataspace: HDF5 takes no
    // zero-length buffer.
    const bool empty = !scalar && values.empty();
    const H5 s(scalar ? H5Screate(H5S_SCALAR) : empty ? H5Screate(H5S_NULL) : H5Screate_simple(1, &len, nullptr),
               H5Sclose);
    const H5 a(H5Acreate2(file.id, name, str.id, s.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const auto p = strings(values);
    if (a.id < 0 || (!empty && H5Awrite(a.id, str.id, p.data()) < 0))
      throw std::runtime_error("cannot write " + path + ":/@" + name);
  };
  std::vector<std::string> names;
  for (const Column& c : cols) names.push_back(c.name);
  attribute("columns", names, false);
  attribute("varied_keys", scan.varied_keys, false);
  attribute("scan_file", {scan.source}, true);
  attribute("base", {scan.base}, true);
  attribute("output", {scan.output}, true);
  // What the command line added: with the scan file, all that decides the points' scenes.
  attribute("set", scan.command_line_set, false);
  attribute("cases", scan.cases, false);
}

}  // namespace

// Through temporary files and renames: a reader, or a crash, never sees half a table.
void write_tables(const ScanFile& scan, const std::vector<Point>& points) {
  const std::vector<Column> cols = table_columns(scan, points);
  const std::string csv = (fs::path(scan.output) / "scan.csv").string();
  const std::string h5 = (fs::path(scan.output) / "scan.h5").string();
  write_csv(csv + ".tmp", cols, points.size());
  write_h5(h5 + ".tmp", scan, cols, points.size());
  fs::rename(csv + ".tmp", csv);
  fs::rename(h5 + ".tmp", h5);
}

}  // namespace stribeck
