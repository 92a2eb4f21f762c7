#include "trajectory_formats.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <regex>

namespace granular {
namespace {

const char* kind_name(GrainKind k) { return k == GrainKind::Bottom ? "bottom" : k == GrainKind::Top ? "top" : "free"; }
int type_of(GrainKind k) { return static_cast<int>(k) + 1; }  // the LAMMPS export's atom types

// The cell a frame lives in: x in [0, width); y between the outer edges of the wall
// rows, or [0, height) when periodic.
struct Cell {
  double ylo, yhi;
};
Cell cell_of(const Box& b) {
  if (b.periodic_y) return {0.0, b.height};
  return {b.y_bottom - b.wall_radius, b.y_top + b.wall_radius};
}

// ---- base64 for VTK's inline binary arrays ----
constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

void append_base64(std::string& out, const unsigned char* p, std::size_t n) {
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += kB64[v >> 18];
    out += kB64[(v >> 12) & 63];
    out += kB64[(v >> 6) & 63];
    out += kB64[v & 63];
  }
  if (i < n) {
    std::uint32_t v = p[i] << 16;
    if (i + 1 < n) v |= p[i + 1] << 8;
    out += kB64[v >> 18];
    out += kB64[(v >> 12) & 63];
    out += i + 1 < n ? kB64[(v >> 6) & 63] : '=';
    out += '=';
  }
}

// One array as VTK's "binary" format: base64 of a UInt64 byte count followed by the
// little-endian values, one stream (header_type="UInt64", no compressor).
template <class T>
void binary_array(std::string& out, const char* type, const char* name, int components, const std::vector<T>& v) {
  static_assert(std::endian::native == std::endian::little, "VTK files are written little-endian");
  out += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"binary\">\n          ",
                     type, name, components);
  const std::uint64_t bytes = v.size() * sizeof(T);
  std::vector<unsigned char> raw(sizeof bytes + bytes);
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  if (bytes) std::memcpy(raw.data() + sizeof bytes, v.data(), bytes);
  append_base64(out, raw.data(), raw.size());
  out += "\n        </DataArray>\n";
}

}  // namespace

void append_extxyz(std::string& out, const TrajectoryFrame& f) {
  const State& s = f.state;
  const Cell c = cell_of(f.box);
  auto it = std::back_inserter(out);
  fmt::format_to(it, "{}\n", s.size());
  fmt::format_to(it,
                 "Lattice=\"{} 0 0 0 {} 0 0 0 1\" Origin=\"0 {} -0.5\" pbc=\"T {} F\" "
                 "Properties=id:I:1:type:I:1:kind:S:1:pos:R:3:velo:R:3:forces:R:3:radius:R:1:mass:R:1:"
                 "contacts:I:1:rattler:I:1 step={} time={} nu={} relaxed={} n_free={} contacts_total={} k_n={} "
                 "gamma_n={} non_attractive={}\n",
                 f.box.width, c.yhi - c.ylo, c.ylo, f.box.periodic_y ? "T" : "F", f.step, f.time, f.nu,
                 f.relaxed ? "T" : "F", s.n_free, f.contacts.size(), f.law.k_n, f.law.gamma_n,
                 f.law.non_attractive ? "T" : "F");
  for (int i = 0; i < s.size(); ++i)
    fmt::format_to(it, "{} {} {} {} {} 0 {} {} 0 {} {} 0 {} {} {} {}\n", i + 1, type_of(s.kind[i]), kind_name(s.kind[i]),
                   s.x[i], s.y[i], s.vx[i], s.vy[i], f.fx[i], f.fy[i], s.radius[i], s.mass[i], f.contact_count[i],
                   int(f.rattler[i]));
}

void append_vtp(std::string& out, const TrajectoryFrame& f) {
  const State& s = f.state;
  const int n = s.size();
  // Points: the grains, then an image of j for each contact whose branch crosses a
  // periodic seam (the segment i -> x_i - branch would otherwise span the cell).
  std::vector<double> pts;
  pts.reserve(3 * (n + 16));
  for (int i = 0; i < n; ++i) pts.insert(pts.end(), {s.x[i], s.y[i], 0.0});
  std::vector<int> image_of;  // particle each image point copies
  std::vector<std::int64_t> conn, offsets;
  conn.reserve(2 * f.contacts.size());
  offsets.reserve(f.contacts.size());
  for (const FrameContact& k : f.contacts) {
    const double xj = s.x[k.i] - k.branch_x, yj = s.y[k.i] - k.branch_y;
    std::int64_t end = k.j;
    if (xj != s.x[k.j] || yj != s.y[k.j]) {
      end = n + static_cast<std::int64_t>(image_of.size());
      image_of.push_back(k.j);
      pts.insert(pts.end(), {xj, yj, 0.0});
    }
    conn.push_back(k.i);
    conn.push_back(end);
    offsets.push_back(static_cast<std::int64_t>(conn.size()));
  }
  const int points = n + static_cast<int>(image_of.size());
  auto per_point = [&](auto value) {
    using T = decltype(value(0));
    std::vector<T> v(points);
    for (int p = 0; p < points; ++p) v[p] = value(p < n ? p : image_of[p - n]);
    return v;
  };
  std::vector<std::int64_t> id = per_point([](int i) { return std::int64_t(i + 1); });
  std::vector<std::int32_t> type = per_point([&](int i) { return std::int32_t(type_of(s.kind[i])); });
  std::vector<double> radius = per_point([&](int i) { return s.radius[i]; });
  std::vector<double> mass = per_point([&](int i) { return s.mass[i]; });
  std::vector<std::int32_t> count = per_point([&](int i) { return std::int32_t(f.contact_count[i]); });
  std::vector<std::uint8_t> rattler = per_point([&](int i) { return f.rattler[i]; });
  std::vector<std::uint8_t> image(points, 0);
  std::fill(image.begin() + n, image.end(), 1);
  std::vector<double> vel(3 * points), force(3 * points);
  for (int p = 0; p < points; ++p) {
    const int i = p < n ? p : image_of[p - n];
    vel[3 * p] = s.vx[i], vel[3 * p + 1] = s.vy[i], vel[3 * p + 2] = 0.0;
    force[3 * p] = f.fx[i], force[3 * p + 1] = f.fy[i], force[3 * p + 2] = 0.0;
  }
  std::vector<double> cforce, overlap, branch;
  std::vector<std::int64_t> id1, id2;
  for (const FrameContact& k : f.contacts) {
    cforce.push_back(k.force);
    overlap.push_back(k.overlap);
    branch.insert(branch.end(), {k.branch_x, k.branch_y, 0.0});
    id1.push_back(k.i + 1);
    id2.push_back(k.j + 1);
  }

  const Cell c = cell_of(f.box);
  auto it = std::back_inserter(out);
  out += "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n    <FieldData>\n";
  fmt::format_to(it,
                 "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n"
                 "      <DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n"
                 "      <DataArray type=\"Float64\" Name=\"nu\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n"
                 "      <DataArray type=\"UInt8\" Name=\"relaxed\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n"
                 "      <DataArray type=\"Float64\" Name=\"cell\" NumberOfTuples=\"1\" NumberOfComponents=\"4\" "
                 "format=\"ascii\">0 {} {} {}</DataArray>\n"
                 "      <DataArray type=\"UInt8\" Name=\"periodic_y\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n"
                 "      <DataArray type=\"Int64\" Name=\"n_free\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n",
                 f.time, f.step, f.nu, f.relaxed ? 1 : 0, f.box.width, c.ylo, c.yhi, f.box.periodic_y ? 1 : 0, s.n_free);
  out += "    </FieldData>\n";
  fmt::format_to(it,
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"0\">\n      <PointData Scalars=\"radius\">\n",
                 points, f.contacts.size());
  binary_array(out, "Int64", "id", 1, id);
  binary_array(out, "Int32", "type", 1, type);
  binary_array(out, "Float64", "radius", 1, radius);
  binary_array(out, "Float64", "mass", 1, mass);
  binary_array(out, "Float64", "velocity", 3, vel);
  binary_array(out, "Float64", "force", 3, force);
  binary_array(out, "Int32", "contacts", 1, count);
  binary_array(out, "UInt8", "rattler", 1, rattler);
  binary_array(out, "UInt8", "image", 1, image);
  out += "      </PointData>\n      <CellData Scalars=\"force\">\n";
  binary_array(out, "Float64", "force", 1, cforce);
  binary_array(out, "Float64", "overlap", 1, overlap);
  binary_array(out, "Float64", "branch", 3, branch);
  binary_array(out, "Int64", "id1", 1, id1);
  binary_array(out, "Int64", "id2", 1, id2);
  out += "      </CellData>\n      <Points>\n";
  binary_array(out, "Float64", "Points", 3, pts);
  out += "      </Points>\n      <Lines>\n";
  binary_array(out, "Int64", "connectivity", 1, conn);
  binary_array(out, "Int64", "offsets", 1, offsets);
  out += "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

void append_dump_local(std::string& out, const TrajectoryFrame& f) {
  // The layout of LAMMPS's dump local (dump_local.cpp): the box as "ITEM: BOX
  // BOUNDS" with its boundary flags, then one line per entry. The rough walls are
  // fixed boundaries in y (ff); 2D, so z is periodic and one unit thick.
  const Cell c = cell_of(f.box);
  auto it = std::back_inserter(out);
  fmt::format_to(it,
                 "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ENTRIES\n{}\nITEM: BOX BOUNDS pp {} pp\n{:.16e} {:.16e}\n"
                 "{:.16e} {:.16e}\n{:.16e} {:.16e}\nITEM: ENTRIES index id1 id2 dx dy force overlap\n",
                 f.step, f.contacts.size(), f.box.periodic_y ? "pp" : "ff", 0.0, f.box.width, c.ylo, c.yhi, -0.5, 0.5);
  long long index = 0;
  for (const FrameContact& k : f.contacts)
    fmt::format_to(it, "{} {} {} {} {} {} {}\n", ++index, k.i + 1, k.j + 1, k.branch_x, k.branch_y, k.force, k.overlap);
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries)
    out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.time, e.file);
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

bool vtp_time_value(const std::string& head, double& time) {
  static const std::regex field(R"re(Name="TimeValue"[^>]*>([^<]*)<)re");
  std::smatch m;
  if (!std::regex_search(head, m, field)) return false;
  try {
    time = std::stod(m[1].str());
  } catch (...) {
    return false;
  }
  return true;
}

}  // namespace granular
