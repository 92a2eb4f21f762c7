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
#include <ostream>
#include <string_view>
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

}  // namespace

ConfigurationFile parse_configuration(std::istream& in, const std::string& source_name) {
  const std::string source = source_name.empty() ? std::string("<configuration>") : source_name;
  Problems problems(source);
  const std::string allowed = "x, y, radius, vx, vy, mass, kind";

  std::string line;
  std::size_t line_no = 0;
  auto next_line = [&]() -> bool {
    while (std::getline(in, line)) {
      ++line_no;
      // Spreadsheets start a UTF-8 CSV with a byte-order mark: it is no part of the header.
      if (line_no == 1 && line.rfind("\xef\xbb\xbf", 0) == 0) line.erase(0, 3);
      if (line.find('\0') != std::string::npos) {
        problems.add(line_no, "a NUL byte: this is not a text file (a configuration is a CSV with a header such as "
                              "x,y,radius,vx,vy,mass,kind; check that the path names the CSV, not a binary)");
        problems.raise();
      }
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto t = trim(line);
      if (t.empty() || t.front() == '#') continue;
      return true;
    }
    return false;
  };

  // Header.
  if (!next_line()) {
    problems.add_file(
        "missing header row: the file has no lines besides blank and # comment lines (the first line must name the "
        "columns, e.g. x,y,radius,vx,vy,mass,kind, followed by one row per particle)");
    problems.raise();
  }
  std::array<int, NumColumns> where{};  // column index of each quantity, -1 = absent
  where.fill(-1);
  const auto header = split(line);
  const std::size_t header_line = line_no;
  {
    double dummy = 0;
    if (parse_number(header.front(), dummy)) {
      problems.add(header_line, "missing header row: the first line starts with the number " +
                                    quoted(header.front()) +
                                    " (add a first line naming the columns, e.g. x,y,radius,vx,vy,mass,kind)");
      problems.raise();
    }
  }
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string name = lower(header[c]);
    const std::string col = "column " + std::to_string(c + 1);
    const auto it = std::find_if(kColumnNames.begin(), kColumnNames.end(),
                                 [&](const char* n) { return name == n; });
    if (it == kColumnNames.end()) {
      std::size_t best = 0, best_d = static_cast<std::size_t>(-1);
      for (std::size_t k = 0; k < kColumnNames.size(); ++k) {
        const auto d = edit_distance(name, kColumnNames[k]);
        if (d < best_d) best_d = d, best = k;
      }
      problems.add(header_line, col + ": unknown column " + quoted(header[c]) + " (allowed: " + allowed +
                                    "; did you mean " + kColumnNames[best] + "?)");
      continue;
    }
    const auto k = static_cast<std::size_t>(it - kColumnNames.begin());
    if (where[k] >= 0) {
      problems.add(header_line, col + ": duplicate column " + quoted(header[c]) + " (already column " +
                                    std::to_string(where[k] + 1) + "; remove one of them)");
      continue;
    }
    where[k] = static_cast<int>(c);
  }
  for (int k : {X, Y, Radius})
    if (where[static_cast<std::size_t>(k)] < 0)
      problems.add(header_line, std::string("missing required column '") + kColumnNames[static_cast<std::size_t>(k)] +
                                    "' in the header (the header must name x, y and radius; optional: vx, vy, "
                                    "mass, kind)");
  if (!problems.empty()) problems.raise();

  ConfigurationFile file;
  file.has_velocity = where[Vx] >= 0 || where[Vy] >= 0;
  file.has_mass = where[Mass] >= 0;
  file.has_kind = where[Kind] >= 0;

  std::vector<Row> rows;
  while (next_line()) {
    const auto fields = split(line);
    if (fields.size() != header.size()) {
      problems.add(line_no, std::to_string(fields.size()) + (fields.size() < header.size() ? " fields, too few" : " fields, too many") +
                                ": the header has " + std::to_string(header.size()) +
                                (fields.size() < header.size() ? " (truncated file? every row needs one value per column)"
                                                               : " (a stray comma? every row needs one value per column)"));
      continue;
    }
    Row row;
    bool ok = true;
    for (std::size_t k = 0; k < NumColumns; ++k) {
      const int c = where[k];
      if (c < 0) continue;
      const std::string_view text = fields[static_cast<std::size_t>(c)];
      const std::string col = "column " + std::to_string(c + 1) + " (" + kColumnNames[k] + ")";
      if (k == Kind) {
        const std::string v = lower(text);
        if (v == "free")
          row.kind = GrainKind::Free;
        else if (v == "bottom")
          row.kind = GrainKind::Bottom;
        else if (v == "top")
          row.kind = GrainKind::Top;
        else {
          problems.add(line_no, col + ": unknown kind " + quoted(text) + " (allowed: free, bottom, top)");
          ok = false;
        }
        continue;
      }
      double v = 0;
      if (!parse_number(text, v)) {
        problems.add(line_no, col + ": " + (text.empty() ? std::string("empty value") : quoted(text)) +
                                  " is not a number (write a decimal number such as 0.5 or 1e-3)");
        ok = false;
        continue;
      }
      if (!std::isfinite(v)) {
        problems.add(line_no, col + ": " + quoted(text) + " is not a finite number (NaN and infinity are not "
                                                          "allowed; check the program that wrote the file)");
        ok = false;
        continue;
      }
      if ((k == Radius || k == Mass) && !(v > 0)) {
        problems.add(line_no, col + ": " + quoted(text) + " must be > 0 (every " +
                                  (k == Radius ? "radius" : "mass") + " must be positive)");
        ok = false;
        continue;
      }
      // Lengths are in units of the mean diameter: a far smaller grain's mass
      // ((R / R_mean)^2) and collision time underflow, and so does the time step.
      if (k == Radius && v < kMinRadius) {
        problems.add(line_no, col + ": radius " + quoted(text) + " is below " + fmt::format("{:g}", kMinRadius) +
                                  " (lengths are in units of the mean grain diameter; so small a grain's mass and "
                                  "collision time underflow): remove the grain or give its real radius");
        ok = false;
        continue;
      }
      row.v[k] = v;
    }
    if (ok) rows.push_back(row);
  }
  if (in.bad()) problems.add_file("read error after line " + std::to_string(line_no) + " (check the file and the disk)");
  if (!problems.empty()) problems.raise();

  const auto n_free = std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.kind == GrainKind::Free; });
  if (n_free == 0) {
    problems.add_file(rows.empty() ? "no particles: the file has a header but no rows (add one row per grain)"
                                   : "no free grains: every row is a wall particle (kind bottom or top); add rows "
                                     "with kind free");
    problems.raise();
  }

  // Free grains first, then wall particles, each in file order.
  std::stable_partition(rows.begin(), rows.end(), [](const Row& r) { return r.kind == GrainKind::Free; });
  State& s = file.state;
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
    s.inv_mass[e] = file.has_mass ? 1.0 / r.v[Mass] : 0.0;
    s.kind[i] = r.kind;
  }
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
