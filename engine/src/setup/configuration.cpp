// Configurations as CSV: read with every problem named (file, line, column, value,
// fix), written with %.17g so that a read gives the same bits back.
#include "granular/configuration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <string_view>
#include <utility>
#include <vector>

#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "input_file.hpp"
#include "text.hpp"

namespace granular {
namespace {

using text::edit_distance;
using text::lower;
using text::parse_number;
using text::quoted;
using text::trim;

enum Column { X = 0, Y, Radius, Vx, Vy, Mass, Kind, NumColumns };
constexpr double kMinRadius = 1e-6;
constexpr std::array<const char*, NumColumns> kColumnNames = {"x", "y", "radius", "vx", "vy", "mass", "kind"};
constexpr const char* kAllowedColumns = "x, y, radius, vx, vy, mass, kind";
constexpr std::size_t kMaxProblems = 20;

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

struct Row {
  double v[NumColumns - 1] = {0, 0, 0, 0, 0, 0};
  GrainKind kind = GrainKind::Free;
};

class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}
  void add(std::size_t line, const std::string& text) {
    ++count_;
    if (list_.size() < kMaxProblems) list_.push_back(source_ + ":" + std::to_string(line) + ": " + text);
  }
  void add_file(const std::string& text) {
    ++count_;
    if (list_.size() < kMaxProblems) list_.push_back(source_ + ": " + text);
  }
  bool empty() const { return count_ == 0; }
  [[noreturn]] void raise() {
    if (count_ > list_.size())
      list_.push_back(source_ + ": ... and " + std::to_string(count_ - list_.size()) + " more problems");
    throw Error(ErrorKind::Input, list_);
  }

 private:
  std::string source_;
  std::vector<std::string> list_;
  std::size_t count_ = 0;
};

// The lines that hold something, in order: blank and # comment lines skipped, a
// spreadsheet's byte-order mark and a CR line end dropped. A NUL byte ends the read.
class Lines {
 public:
  Lines(std::istream& in, Problems& problems) : in_(in), problems_(problems) {}
  bool next() {
    while (std::getline(in_, line_)) {
      ++number_;
      // Spreadsheets start a UTF-8 CSV with a byte-order mark: it is no part of the header.
      if (number_ == 1 && line_.rfind("\xef\xbb\xbf", 0) == 0) line_.erase(0, 3);
      if (line_.find('\0') != std::string::npos) {
        problems_.add(number_, "a NUL byte: this is not a text file (a configuration is a CSV with a header such as "
                               "x,y,radius,vx,vy,mass,kind; check that the path names the CSV, not a binary)");
        problems_.raise();
      }
      if (!line_.empty() && line_.back() == '\r') line_.pop_back();
      const auto t = trim(line_);
      if (t.empty() || t.front() == '#') continue;
      return true;
    }
    return false;
  }
  const std::string& text() const { return line_; }
  std::size_t number() const { return number_; }  // of the last line read, skipped ones included

 private:
  std::istream& in_;
  Problems& problems_;
  std::string line_;
  std::size_t number_ = 0;
};

struct Header {
  std::size_t line = 0;     // its line number
  std::size_t columns = 0;  // how many it names
  std::array<int, NumColumns> where{};  // column index of each quantity, -1 = absent
  bool has(Column k) const { return where[static_cast<std::size_t>(k)] >= 0; }
};

// Header cell `c` (0-based): a known quantity named once, else a problem.
void place_column(std::string_view cell, std::size_t c, Header& h, Problems& problems) {
  const std::string name = lower(cell);
  const std::string col = "column " + std::to_string(c + 1);
  const auto it = std::find_if(kColumnNames.begin(), kColumnNames.end(), [&](const char* n) { return name == n; });
  if (it == kColumnNames.end()) {
    std::size_t best = 0, best_d = static_cast<std::size_t>(-1);
    for (std::size_t k = 0; k < kColumnNames.size(); ++k) {
      const auto d = edit_distance(name, kColumnNames[k]);
      if (d < best_d) best_d = d, best = k;
    }
    problems.add(h.line, col + ": unknown column " + quoted(cell) + " (allowed: " + kAllowedColumns +
                             "; did you mean " + kColumnNames[best] + "?)");
    return;
  }
  const auto k = static_cast<std::size_t>(it - kColumnNames.begin());
  if (h.where[k] >= 0) {
    problems.add(h.line, col + ": duplicate column " + quoted(cell) + " (already column " +
                             std::to_string(h.where[k] + 1) + "; remove one of them)");
    return;
  }
  h.where[k] = static_cast<int>(c);
}

// The first line that holds something: it must name the columns, x, y and radius among them.
Header read_header(Lines& lines, Problems& problems) {
  if (!lines.next()) {
    problems.add_file(
        "missing header row: the file has no lines besides blank and # comment lines (the first line must name the "
        "columns, e.g. x,y,radius,vx,vy,mass,kind, followed by one row per particle)");
    problems.raise();
  }
  const auto cells = split(lines.text());
  Header h;
  h.line = lines.number();
  h.columns = cells.size();
  h.where.fill(-1);
  double number = 0;
  if (parse_number(cells.front(), number)) {
    problems.add(h.line, "missing header row: the first line starts with the number " + quoted(cells.front()) +
                             " (add a first line naming the columns, e.g. x,y,radius,vx,vy,mass,kind)");
    problems.raise();
  }
  for (std::size_t c = 0; c < cells.size(); ++c) place_column(cells[c], c, h, problems);
  for (Column k : {X, Y, Radius})
    if (!h.has(k))
      problems.add(h.line, std::string("missing required column '") + kColumnNames[static_cast<std::size_t>(k)] +
                               "' in the header (the header must name x, y and radius; optional: vx, vy, "
                               "mass, kind)");
  if (!problems.empty()) problems.raise();
  return h;
}

// A kind cell; false (and a problem) when it names none.
bool parse_kind(std::string_view text, const std::string& col, std::size_t line, Problems& problems, GrainKind& kind) {
  const std::string v = lower(text);
  if (v == "free")
    kind = GrainKind::Free;
  else if (v == "bottom")
    kind = GrainKind::Bottom;
  else if (v == "top")
    kind = GrainKind::Top;
  else {
    problems.add(line, col + ": unknown kind " + quoted(text) + " (allowed: free, bottom, top)");
    return false;
  }
  return true;
}

// A numeric cell of quantity k; false (and a problem) when it is not a number the
// engine can use.
bool parse_quantity(Column k, std::string_view text, const std::string& col, std::size_t line, Problems& problems,
                    double& out) {
  double v = 0;
  if (!parse_number(text, v)) {
    problems.add(line, col + ": " + (text.empty() ? std::string("empty value") : quoted(text)) +
                           " is not a number (write a decimal number such as 0.5 or 1e-3)");
    return false;
  }
  if (!std::isfinite(v)) {
    problems.add(line, col + ": " + quoted(text) + " is not a finite number (NaN and infinity are not "
                                                   "allowed; check the program that wrote the file)");
    return false;
  }
  if ((k == Radius || k == Mass) && !(v > 0)) {
    problems.add(line, col + ": " + quoted(text) + " must be > 0 (every " + (k == Radius ? "radius" : "mass") +
                           " must be positive)");
    return false;
  }
  // Lengths are in units of the mean diameter: a far smaller grain's mass
  // ((R / R_mean)^2) and collision time underflow, and so does the time step.
  if (k == Radius && v < kMinRadius) {
    problems.add(line, col + ": radius " + quoted(text) + " is below " + fmt::format("{:g}", kMinRadius) +
                           " (lengths are in units of the mean grain diameter; so small a grain's mass and "
                           "collision time underflow): remove the grain or give its real radius");
    return false;
  }
  out = v;
  return true;
}

// One row's cells, one per header column; nothing when any is bad (each named).
std::optional<Row> parse_row(const std::vector<std::string_view>& cells, const Header& h, std::size_t line,
                             Problems& problems) {
  Row row;
  bool ok = true;
  for (std::size_t k = 0; k < NumColumns; ++k) {
    const int c = h.where[k];
    if (c < 0) continue;
    const std::string_view text = cells[static_cast<std::size_t>(c)];
    const std::string col = "column " + std::to_string(c + 1) + " (" + kColumnNames[k] + ")";
    const bool read = k == Kind ? parse_kind(text, col, line, problems, row.kind)
                                : parse_quantity(static_cast<Column>(k), text, col, line, problems, row.v[k]);
    if (!read) ok = false;
  }
  if (!ok) return std::nullopt;
  return row;
}

// Every row after the header; a row with the wrong number of cells or a bad one is
// named and left out.
std::vector<Row> read_rows(Lines& lines, const Header& h, Problems& problems) {
  std::vector<Row> rows;
  while (lines.next()) {
    const auto cells = split(lines.text());
    if (cells.size() != h.columns) {
      const bool few = cells.size() < h.columns;
      problems.add(lines.number(), std::to_string(cells.size()) + (few ? " fields, too few" : " fields, too many") +
                                       ": the header has " + std::to_string(h.columns) +
                                       (few ? " (truncated file? every row needs one value per column)"
                                            : " (a stray comma? every row needs one value per column)"));
      continue;
    }
    if (const auto row = parse_row(cells, h, lines.number(), problems)) rows.push_back(*row);
  }
  return rows;
}

// Free grains first, then wall particles, each in file order.
State to_state(std::vector<Row> rows, std::size_t n_free, bool has_mass) {
  std::stable_partition(rows.begin(), rows.end(), [](const Row& r) { return r.kind == GrainKind::Free; });
  State s;
  s.resize(static_cast<int>(rows.size()));
  s.n_free = static_cast<int>(n_free);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const Row& r = rows[i];
    s.x[e] = r.v[X];
    s.y[e] = r.v[Y];
    s.radius[e] = r.v[Radius];
    s.vx[e] = r.v[Vx];
    s.vy[e] = r.v[Vy];
    s.mass[e] = r.v[Mass];
    s.inv_mass[e] = has_mass ? 1.0 / r.v[Mass] : 0.0;
    s.kind[i] = r.kind;
  }
  return s;
}

}  // namespace

ConfigurationFile parse_configuration(std::istream& in, const std::string& source_name) {
  Problems problems(source_name.empty() ? std::string("<configuration>") : source_name);
  Lines lines(in, problems);
  const Header header = read_header(lines, problems);
  std::vector<Row> rows = read_rows(lines, header, problems);
  if (in.bad()) problems.add_file("read error after line " + std::to_string(lines.number()) + " (check the file and the disk)");
  if (!problems.empty()) problems.raise();

  const auto n_free = std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.kind == GrainKind::Free; });
  if (n_free == 0) {
    problems.add_file(rows.empty() ? "no particles: the file has a header but no rows (add one row per grain)"
                                   : "no free grains: every row is a wall particle (kind bottom or top); add rows "
                                     "with kind free");
    problems.raise();
  }

  ConfigurationFile file;
  file.has_velocity = header.has(Vx) || header.has(Vy);
  file.has_mass = header.has(Mass);
  file.has_kind = header.has(Kind);
  file.state = to_state(std::move(rows), static_cast<std::size_t>(n_free), file.has_mass);
  return file;
}

ConfigurationFile read_configuration(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorKind::Input,
                "cannot read configuration file '" + path + "': it is a folder (give the path of a .csv file)");
  const char* fix = " (check the path; it is resolved against the scene file's folder)";
  check_input_file(path, "configuration file", fix);  // no device, no FIFO
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw Error(ErrorKind::Input, "cannot read configuration file '" + path + "': " + std::strerror(err) + fix);
  }
  // A failed read (EIO) ends the stream early: say so, not what the cut made of the text.
  const Error read_error(ErrorKind::Input,
                         "cannot read configuration file '" + path + "': read error (check the file and the disk)");
  ConfigurationFile c;
  try {
    c = parse_configuration(in, path);
  } catch (const Error&) {
    if (in.bad()) throw read_error;
    throw;
  }
  if (in.bad()) throw read_error;
  return c;
}

namespace {
const char* kConfigurationHeader = "x,y,radius,vx,vy,mass,kind\n";

void append_configuration_row(std::string& out, const State& s, int i) {
  auto at = [](const Eigen::ArrayXd& a, int k) { return k < a.size() ? a[k] : 0.0; };
  const GrainKind k = static_cast<std::size_t>(i) < s.kind.size() ? s.kind[static_cast<std::size_t>(i)] : GrainKind::Free;
  const char* kind = k == GrainKind::Bottom ? "bottom" : k == GrainKind::Top ? "top" : "free";
  fmt::format_to(std::back_inserter(out), "{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", at(s.x, i),
                 at(s.y, i), at(s.radius, i), at(s.vx, i), at(s.vy, i), at(s.mass, i), kind);
}
}  // namespace

void write_configuration(std::ostream& out, const State& s) {
  out << kConfigurationHeader;
  std::string row;
  for (int i = 0; i < s.size(); ++i) {
    row.clear();
    append_configuration_row(row, s, i);
    out << row;
  }
}

// Whole or absent (atomic_file.hpp): a full disk or a crash leaves the previous
// file whole and no stub of a new one. Rows go out in pieces, so a state of 10^7
// grains is never held as text all at once.
void write_configuration(const std::string& path, const State& s) {
  AtomicFile f(path, "an earlier file there is left as it was (free some disk space, or choose a folder you may write to)",
               "configuration file");
  std::string text = kConfigurationHeader;
  for (int i = 0; i < s.size(); ++i) {
    append_configuration_row(text, s, i);
    if (text.size() >= (1u << 20)) {
      f.write(text);
      text.clear();
    }
  }
  f.write(text);
  f.commit();
}

}  // namespace granular
