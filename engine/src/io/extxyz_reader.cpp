#include "granular/extxyz_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "granular/error.hpp"
#include "text.hpp"

namespace granular {
namespace {

constexpr long long kMaxParticles = 10'000'000;

struct Reader {
  std::string source;
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw Error(ErrorKind::Input, fmt::format("{}:{}: {}", source, line, what));
  }
};

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    out.push_back(l);
    if (end == text.size()) break;
    start = end + 1;
  }
  return out;
}

std::vector<std::string_view> words_of(std::string_view l) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < l.size()) {
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
    if (i > b) out.push_back(l.substr(b, i - b));
  }
  return out;
}

// key=value and key="value with spaces" pairs of the comment line; keys lower-cased.
std::vector<std::pair<std::string, std::string>> pairs_of(std::string_view l, const Reader& r) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t i = 0;
  while (i < l.size()) {
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    if (i >= l.size()) break;
    const std::size_t k = i;
    while (i < l.size() && l[i] != '=' && l[i] != ' ' && l[i] != '\t') ++i;
    const std::string key = text::lower(l.substr(k, i - k));
    if (i >= l.size() || l[i] != '=') {
      out.emplace_back(key, "T");  // a bare flag
      continue;
    }
    ++i;
    std::string value;
    if (i < l.size() && l[i] == '"') {
      const std::size_t close = l.find('"', i + 1);
      if (close == std::string_view::npos) r.fail(2, fmt::format("the value of {} opens a quote it never closes", key));
      value = std::string(l.substr(i + 1, close - i - 1));
      i = close + 1;
    } else {
      const std::size_t b = i;
      while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
      value = std::string(l.substr(b, i - b));
    }
    out.emplace_back(key, value);
  }
  return out;
}

double number(std::string_view w, const Reader& r, std::size_t line, const std::string& what) {
  double v = 0.0;
  if (!text::parse_number(w, v) || !std::isfinite(v))
    r.fail(line, fmt::format("{}: {} is not a finite number", what, text::quoted(w)));
  return v;
}

bool flag(std::string_view v) {
  const std::string l = text::lower(v);
  return l == "t" || l == "true" || l == "1";
}

struct Column {
  std::string name;
  char type = 'R';
  int count = 1, first = 0;  // its words on a particle's line
};

}  // namespace

ExtXyzFrame parse_extxyz_frame(std::string_view content, const std::string& source_name) {
  const Reader r{source_name};
  const std::vector<std::string_view> lines = lines_of(content);
  if (lines.size() < 2 || text::trim(lines[0]).empty())
    r.fail(1, "not an extended XYZ frame: the first line must be the number of particles");
  double count_d = 0.0;
  const std::string_view count_text = text::trim(lines[0]);
  if (count_text.find(',') != std::string_view::npos)
    r.fail(1, "this looks like a configuration CSV, which has no cell (no box size): the moduli need an extended XYZ "
              "frame, as granular run --trajectory DIR and the GUI's Export frame write them");
  if (!text::parse_number(count_text, count_d) || count_d != std::floor(count_d) || count_d < 1 ||
      count_d > static_cast<double>(kMaxParticles))
    r.fail(1, fmt::format("the particle count {} must be a whole number in [1, {}]", text::quoted(count_text),
                          kMaxParticles));
  const long long n = static_cast<long long>(count_d);
  if (static_cast<long long>(lines.size()) < n + 2)
    r.fail(lines.size(), fmt::format("the frame says {} particles but holds {} lines of them", n,
                                     static_cast<long long>(lines.size()) - 2));

  // The comment line: cell, columns, law.
  ExtXyzFrame f;
  std::vector<double> lattice, origin = {0.0, 0.0, 0.0};
  std::string pbc, properties;
  for (const auto& kv : pairs_of(lines[1], r)) {
    const std::string& key = kv.first;
    const std::string& value = kv.second;
    auto numbers = [&] {
      std::vector<double> v;
      for (std::string_view w : words_of(value)) v.push_back(number(w, r, 2, key));
      return v;
    };
    if (key == "lattice") lattice = numbers();
    else if (key == "origin") origin = numbers();
    else if (key == "pbc") pbc = text::lower(value);
    else if (key == "properties") properties = value;
    else if (key == "k_n") f.law.k_n = number(value, r, 2, "k_n");
    else if (key == "gamma_n") f.law.gamma_n = number(value, r, 2, "gamma_n");
    else if (key == "non_attractive") f.law.non_attractive = flag(value);
    else if (key == "relaxed") f.relaxed = flag(value);
    else if (key == "step") {
      const double v = number(value, r, 2, "step");
      if (!(std::fabs(v) < 9e18)) r.fail(2, fmt::format("step {} is out of range", text::quoted(value)));
      f.step = static_cast<long long>(v);
    }
    else if (key == "time") f.time = number(value, r, 2, "time");
  }
  if (lattice.empty())
    r.fail(2, "the frame has no cell (no Lattice=\"...\"): the moduli need the box; use a frame written by "
              "granular run --trajectory or the GUI's Export frame (a configuration CSV carries no cell)");
  if (lattice.size() != 9) r.fail(2, fmt::format("Lattice holds {} numbers, not 9", lattice.size()));
  if (origin.size() != 3) r.fail(2, fmt::format("Origin holds {} numbers, not 3", origin.size()));
  const double w = lattice[0], ly = lattice[4];
  const double scale = std::max(std::fabs(w), std::fabs(ly));
  for (int k : {1, 2, 3, 5, 6, 7})
    if (std::fabs(lattice[k]) > 1e-12 * scale)
      r.fail(2, "the cell is not a rectangle (Lattice has off-diagonal terms): only rectangular cells are read");
  if (!(w > 0.0) || !(ly > 0.0)) r.fail(2, fmt::format("the cell {:g} x {:g} must have positive sides", w, ly));
  const std::vector<std::string_view> p = words_of(pbc);
  if (p.size() != 3 || !flag(p[0]) || flag(p[2]))
    r.fail(2, "pbc must be \"T T F\" (a periodic box) or \"T F F\" (x periodic, walls below and above)");
  const bool periodic = flag(p[1]);

  std::vector<Column> columns;
  {
    std::vector<std::string> parts;
    std::stringstream ss(properties);
    for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
    if (parts.empty() || parts.size() % 3 != 0)
      r.fail(2, "Properties must be name:type:count triples (e.g. Properties=species:S:1:pos:R:3:radius:R:1)");
    int first = 0;
    for (std::size_t k = 0; k < parts.size(); k += 3) {
      Column c;
      c.name = text::lower(parts[k]);
      c.type = parts[k + 1].empty() ? '?' : static_cast<char>(std::toupper(static_cast<unsigned char>(parts[k + 1][0])));
      double cnt = 0;
      if (!text::parse_number(parts[k + 2], cnt) || cnt < 1 || cnt > 9 || cnt != std::floor(cnt))
        r.fail(2, fmt::format("Properties: the count of {} must be 1 to 9", text::quoted(parts[k])));
      c.count = static_cast<int>(cnt);
      c.first = first;
      first += c.count;
      columns.push_back(c);
    }
  }
  auto column = [&](const char* name) -> const Column* {
    for (const Column& c : columns)
      if (c.name == name) return &c;
    return nullptr;
  };
  const Column* pos = column("pos");
  const Column* radius = column("radius");
  if (!pos || pos->count < 2) r.fail(2, "Properties has no pos:R:3 (or pos:R:2) column");
  if (!radius) r.fail(2, "Properties has no radius:R:1 column: the grains' radii are needed");
  const Column* velo = column("velo");
  const Column* mass = column("mass");
  const Column* kind = column("kind");
  const Column* type = kind ? nullptr : column("type");
  if (velo && velo->count < 2) r.fail(2, "Properties: velo must have 2 or 3 components (velo:R:3)");
  for (const Column* c : {radius, mass, kind, type})
    if (c && c->count != 1) r.fail(2, fmt::format("Properties: {} must have one component ({}:{}:1)", c->name, c->name, c->type));
  if (!(f.law.k_n > 0.0)) r.fail(2, fmt::format("k_n = {:g} must be > 0", f.law.k_n));
  if (!(f.law.gamma_n >= 0.0)) r.fail(2, fmt::format("gamma_n = {:g} must be >= 0", f.law.gamma_n));
  const int words = columns.back().first + columns.back().count;

  struct Particle {
    double x, y, vx, vy, radius, mass;
    GrainKind kind;
  };
  std::vector<Particle> parts;
  parts.reserve(static_cast<std::size_t>(n));
  for (long long k = 0; k < n; ++k) {
    const std::size_t line = static_cast<std::size_t>(k) + 3;
    const std::vector<std::string_view> v = words_of(lines[line - 1]);
    if (static_cast<int>(v.size()) != words)
      r.fail(line, fmt::format("{} values where Properties names {}", v.size(), words));
    Particle q{};
    q.x = number(v[pos->first], r, line, "pos x") - origin[0];
    // Walls keep their absolute heights (the rows say where the cell is); a
    // periodic cell is the engine's [0, W) x [0, H).
    q.y = number(v[pos->first + 1], r, line, "pos y") - (periodic ? origin[1] : 0.0);
    q.radius = number(v[radius->first], r, line, "radius");
    if (!(q.radius > 0.0)) r.fail(line, fmt::format("radius {:g} must be > 0", q.radius));
    if (velo) q.vx = number(v[velo->first], r, line, "velo x"), q.vy = number(v[velo->first + 1], r, line, "velo y");
    if (mass) {
      q.mass = number(v[mass->first], r, line, "mass");
      if (!(q.mass > 0.0)) r.fail(line, fmt::format("mass {:g} must be > 0", q.mass));
    }
    q.kind = GrainKind::Free;
    if (kind) {
      const std::string k2 = text::lower(v[kind->first]);
      if (k2 == "bottom") q.kind = GrainKind::Bottom;
      else if (k2 == "top") q.kind = GrainKind::Top;
      else if (k2 != "free") r.fail(line, fmt::format("kind {} must be free, bottom or top", text::quoted(v[kind->first])));
    } else if (type) {
      const double t = number(v[type->first], r, line, "type");
      if (t == 2) q.kind = GrainKind::Bottom;
      else if (t == 3) q.kind = GrainKind::Top;
    }
    if (periodic && q.kind != GrainKind::Free)
      r.fail(line, "a wall particle in a periodic cell (pbc \"T T F\"): walls need pbc \"T F F\"");
    parts.push_back(q);
  }
  for (std::size_t k = static_cast<std::size_t>(n) + 2; k < lines.size(); ++k)
    if (!text::trim(lines[k]).empty())
      r.fail(k + 1, "the file holds more than one frame (or lines after the frame): give a file of one frame, as "
                    "granular run --trajectory writes them");

  // Free grains first, walls after, each in file order.
  std::stable_partition(parts.begin(), parts.end(), [](const Particle& q) { return q.kind == GrainKind::Free; });
  State& s = f.state;
  s.resize(static_cast<int>(n));
  s.n_free = static_cast<int>(std::count_if(parts.begin(), parts.end(), [](const Particle& q) { return q.kind == GrainKind::Free; }));
  if (s.n_free == 0) r.fail(3, "the frame has no free grain");
  for (int i = 0; i < s.size(); ++i) {
    const Particle& q = parts[static_cast<std::size_t>(i)];
    s.x[i] = q.x - w * std::floor(q.x / w);
    s.y[i] = periodic ? q.y - ly * std::floor(q.y / ly) : q.y;
    s.vx[i] = q.vx, s.vy[i] = q.vy;
    s.radius[i] = q.radius;
    s.mass[i] = q.mass;
    s.inv_mass[i] = i < s.n_free && q.mass > 0.0 ? 1.0 / q.mass : 0.0;
    s.kind[static_cast<std::size_t>(i)] = q.kind;
  }
  // The engine's conditions on a cell: wider than two interaction ranges, so the
  // minimum image is the only image (as a scene's box must be), and not so
  // sparse that a cell list of it would not fit in memory.
  const double r_max = s.radius.maxCoeff();
  const double range = 2.0 * r_max;
  if (!(w > 2.0 * range) || (periodic && !(ly > 2.0 * range)))
    r.fail(2, fmt::format("the cell {:g} x {:g} is too small for its largest grain (radius {:g}): a periodic side must "
                          "exceed twice the largest interaction range, {:g}",
                          w, ly, r_max, 2.0 * range));
  if (w * ly > 1e6 * static_cast<double>(n) + 1e6)
    r.fail(2, fmt::format("the cell {:g} x {:g} holds {} particles: over a million units of area each, not a packing",
                          w, ly, n));
  f.has_mass = mass != nullptr;
  f.has_velocity = velo != nullptr;
  Box& b = f.box;
  b.width = w;
  b.periodic_y = periodic;
  if (periodic) {
    b.height = ly;
  } else {
    const auto bottom = std::find_if(parts.begin(), parts.end(), [](const Particle& q) { return q.kind == GrainKind::Bottom; });
    const auto top = std::find_if(parts.begin(), parts.end(), [](const Particle& q) { return q.kind == GrainKind::Top; });
    if (bottom == parts.end() || top == parts.end())
      r.fail(2, "pbc \"T F F\" (walls) but the frame has no particles of kind bottom and top: its walls are missing");
    b.wall_radius = bottom->radius;
    b.y_bottom = bottom->y;
    b.y_top = top->y;
    if (!(b.y_top > b.y_bottom)) r.fail(2, "the top wall row is not above the bottom one");
  }
  return f;
}

ExtXyzFrame read_extxyz_frame(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(ErrorKind::Input, fmt::format("{}: not a regular file (or missing): give an extended XYZ frame", path));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > (std::uintmax_t{4} << 30))
    throw Error(ErrorKind::Input, fmt::format("{}: {} bytes is more than a frame of {} particles can hold", path, size,
                                              kMaxParticles));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::Input, fmt::format("{}: cannot be opened for reading", path));
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(ErrorKind::Input, fmt::format("{}: a read error", path));
  return parse_extxyz_frame(content, path);
}

}  // namespace granular
