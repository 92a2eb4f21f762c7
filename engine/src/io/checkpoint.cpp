#include "granular/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "granular/scene_file.hpp"
#include "input_file.hpp"
#include "setting_specs.hpp"

namespace granular {
namespace {

constexpr char kMagic[8] = {'G', 'R', 'A', 'N', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;
const long long kRowFields = static_cast<long long>(measurement_fields().size());
const char* const kSections[] = {"SCEN", "OUTP", "WRLD", "STAT", "BOX_", "CNTR", "PROT", "ROWS"};
constexpr unsigned kSectionCount = sizeof kSections / sizeof kSections[0];

// Every Measurement field is 8 bytes and in the table (measurement.hpp); this
// catches a field added to the struct but not to the table.
static_assert(sizeof(Measurement) == 28 * 8, "Measurement changed: update measurement_fields() and kCheckpointVersion");

// ---- writing: explicit little-endian bytes, whatever the host ----
class Writer {
 public:
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void i64(long long v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void str(const std::string& s) {
    u64(s.size());
    buf_.append(s);
  }
  void raw(const char* p, std::size_t n) { buf_.append(p, n); }
  void array(const Eigen::ArrayXd& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) f64(a[i]);
  }
  std::string& bytes() { return buf_; }

 private:
  std::string buf_;
};

// ---- reading: every read bounds-checked; a short read is a truncated section ----
class Reader {
 public:
  Reader(const char* p, std::size_t n, const std::string& source, const std::string& section)
      : p_(p), n_(n), source_(source), section_(section) {}
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  long long i64() { return static_cast<long long>(u64()); }
  double f64() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  std::string str() {
    const std::uint64_t len = u64();
    need(len);
    std::string s(p_ + pos_, static_cast<std::size_t>(len));
    pos_ += static_cast<std::size_t>(len);
    return s;
  }
  unsigned char byte() {
    need(1);
    return static_cast<unsigned char>(p_[pos_++]);
  }
  void array(Eigen::ArrayXd& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = f64();
  }
  std::size_t left() const { return n_ - pos_; }
  void finish() const {
    if (pos_ != n_) fail("section " + section_ + " is " + std::to_string(n_) + " bytes but its content ends after " + std::to_string(pos_));
  }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void need(std::uint64_t k) const {
    if (k > n_ - pos_)
      fail("section " + section_ + " ends early (needs " + std::to_string(k) + " more bytes at offset " +
           std::to_string(pos_) + " of " + std::to_string(n_) + ")");
  }
  const char* p_;
  std::size_t n_, pos_ = 0;
  const std::string& source_;
  std::string section_;
};

const char* kFix =
    "The file is truncated or corrupt (or not a checkpoint): use another checkpoint, or run the scene again from "
    "the start.";

[[noreturn]] void corrupt(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::Input, "checkpoint '" + source + "': " + what + ". " + kFix);
}

void Reader::fail(const std::string& what) const { corrupt(source_, what); }

// Every Measurement field in the table's order (measurement.hpp): a field added
// there is saved without another edit here (but the version must be bumped).
void write_row(Writer& w, const Measurement& m) {
  for (const MeasurementField& f : measurement_fields()) {
    if (f.real) w.f64(m.*f.real);
    else w.i64(m.*f.integer);
  }
}

Measurement read_row(Reader& r) {
  Measurement m;
  for (const MeasurementField& f : measurement_fields()) {
    if (f.real) m.*f.real = r.f64();
    else m.*f.integer = r.i64();
  }
  return m;
}

// The string with every byte that does not start or continue a valid UTF-8
// sequence replaced by '?': what TOML can hold of a name that is not UTF-8.
std::string utf8_or_marked(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (b[i + k] & 0xC0) == 0x80;
    if (ok && len > 1) {  // no overlong forms, surrogates or code points above U+10FFFF
      std::uint32_t cp = c & (0x7F >> len);
      for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (b[i + k] & 0x3F);
      const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
      ok = cp >= least[len] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    }
    if (ok) {
      out.append(s, i, len);
      i += len;
    } else {
      out.push_back('?');
      ++i;
    }
  }
  return out;
}

std::string section_body(const Checkpoint& c, int which) {
  Writer w;
  switch (which) {
    case 0:
      w.str(c.scene_toml);
      break;
    case 1:
      w.str(c.output.csv);
      w.str(c.output.dump);
      w.str(c.settings.name);
      w.str(c.settings.grains.initial_configuration);
      w.str(c.output.trajectory);
      w.i64(static_cast<long long>(c.output.trajectory_format));
      w.i64(c.output.trajectory_every);
      break;
    case 2:
      w.f64(c.world.dt);
      w.f64(c.world.law.k_n);
      w.f64(c.world.law.gamma_n);
      w.i64(c.world.law.non_attractive ? 1 : 0);
      w.i64(static_cast<long long>(c.world.damping));
      w.f64(c.world.skin);
      w.i64(static_cast<long long>(c.world.contact_onset));
      break;
    case 3: {
      const State& s = c.state;
      w.i64(s.size());
      w.i64(s.n_free);
      for (const Eigen::ArrayXd* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.radius, &s.mass, &s.inv_mass})
        w.array(*a);
      for (GrainKind k : s.kind) w.raw(reinterpret_cast<const char*>(&k), 1);
      break;
    }
    case 4:
      w.i64(c.box.periodic_y ? 1 : 0);
      w.f64(c.box.width);
      w.f64(c.box.height);
      w.f64(c.box.y_bottom);
      w.f64(c.box.y_top);
      w.f64(c.box.wall_radius);
      break;
    case 5:
      w.f64(c.counters.time);
      w.i64(c.counters.steps);
      w.f64(c.counters.ledger.initial);
      w.f64(c.counters.ledger.external_work);
      w.f64(c.counters.ledger.dissipated);
      w.f64(c.counters.ledger.kinetic);
      w.f64(c.counters.ledger.potential);
      w.f64(c.counters.last_dissipation);
      break;
    case 6: {
      w.i64(c.protocol.grid_index);
      w.i64(c.protocol.relax_steps);
      w.i64(c.protocol.rows_recorded);
      w.i64(c.protocol.done ? 1 : 0);
      w.i64(c.protocol.direction);
      w.i64(c.protocol.holding ? 1 : 0);
      const Relaxer::Progress& r = c.protocol.relaxer;
      w.i64(static_cast<long long>(r.phase));
      w.i64(r.next_check);
      w.i64(r.interval);
      w.f64(r.force_scale);
      w.f64(r.fire.dt);
      w.f64(r.fire.dt_max);
      w.f64(r.fire.dt_min);
      w.f64(r.fire.alpha);
      w.i64(r.fire.positive_steps);
      w.i64(r.fire.resets);
      w.i64(r.fire.steps);
      w.f64(r.fire.since_reset);
      break;
    }
    case 7:
      w.i64(static_cast<long long>(c.rows.size()));
      w.i64(kRowFields);
      for (const Measurement& m : c.rows) write_row(w, m);
      break;
  }
  return std::move(w.bytes());
}

void read_section(Checkpoint& c, int which, Reader& r, const std::string& source) {
  switch (which) {
    case 0:
      c.scene_toml = r.str();
      break;
    case 1:
      c.output.csv = r.str();
      c.output.dump = r.str();
      if (r.left() > 0) {  // absent from the first version 2 files
        c.settings.name = r.str();
        c.settings.grains.initial_configuration = r.str();
        c.raw_strings = true;
      }
      if (r.left() > 0) {  // absent before trajectories
        c.output.trajectory = r.str();
        const long long format = r.i64();
        if (!is_enum_value<TrajectoryFormat>(format))
          r.fail("section OUTP has an unknown trajectory format " + std::to_string(format));
        c.output.trajectory_format = static_cast<TrajectoryFormat>(format);
        c.output.trajectory_every = r.i64();
        if (c.output.trajectory_every < 0)
          r.fail("section OUTP has a negative trajectory interval " + std::to_string(c.output.trajectory_every));
      }
      break;
    case 2: {
      c.world.dt = r.f64();
      c.world.law.k_n = r.f64();
      c.world.law.gamma_n = r.f64();
      c.world.law.non_attractive = r.i64() != 0;
      const long long d = r.i64();
      if (!is_enum_value<DampingVelocity>(d))
        r.fail("section WRLD has an unknown damping velocity " + std::to_string(d));
      c.world.damping = static_cast<DampingVelocity>(d);
      c.world.skin = r.f64();
      if (r.left() > 0) {  // absent before time.contact_onset
        const long long o = r.i64();
        if (o < 0 || o > static_cast<long long>(ContactOnset::Crossing))
          r.fail("section WRLD has an unknown contact onset " + std::to_string(o));
        c.world.contact_onset = static_cast<ContactOnset>(o);
      }
      break;
    }
    case 3: {
      const long long n = r.i64(), n_free = r.i64();
      // 9 arrays of doubles and one of bytes per particle: check before allocating.
      if (n < 0 || n_free < 0 || n_free > n || r.left() % 73ULL != 0 || static_cast<unsigned long long>(n) != r.left() / 73ULL)
        r.fail("section STAT holds " + std::to_string(r.left()) + " bytes of particle data, which does not fit " +
               std::to_string(n) + " particles (" + std::to_string(n_free) + " free)");
      State& s = c.state;
      s.resize(static_cast<int>(n));
      s.n_free = static_cast<int>(n_free);
      for (Eigen::ArrayXd* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.radius, &s.mass, &s.inv_mass}) r.array(*a);
      s.kind.resize(static_cast<std::size_t>(n));
      for (long long i = 0; i < n; ++i) {
        const unsigned char k = r.byte();
        if (k > 2) r.fail("section STAT: particle " + std::to_string(i) + " has an unknown kind " + std::to_string(k));
        s.kind[static_cast<std::size_t>(i)] = static_cast<GrainKind>(k);
        if ((k == 0) != (i < n_free))
          r.fail("section STAT: particle " + std::to_string(i) + " is " + (k == 0 ? "free" : "a wall particle") +
                 ", but free grains must come first (" + std::to_string(n_free) + " of them)");
      }
      break;
    }
    case 4:
      c.box.periodic_y = r.i64() != 0;
      c.box.width = r.f64();
      c.box.height = r.f64();
      c.box.y_bottom = r.f64();
      c.box.y_top = r.f64();
      c.box.wall_radius = r.f64();
      break;
    case 5:
      c.counters.time = r.f64();
      c.counters.steps = r.i64();
      c.counters.ledger.initial = r.f64();
      c.counters.ledger.external_work = r.f64();
      c.counters.ledger.dissipated = r.f64();
      c.counters.ledger.kinetic = r.f64();
      c.counters.ledger.potential = r.f64();
      c.counters.last_dissipation = r.f64();
      break;
    case 6: {
      c.protocol.grid_index = r.i64();
      c.protocol.relax_steps = r.i64();
      c.protocol.rows_recorded = r.i64();
      c.protocol.done = r.i64() != 0;
      c.protocol.direction = r.i64();
      if (c.protocol.direction != 1 && c.protocol.direction != -1)
        r.fail("section PROT has a sweep direction of " + std::to_string(c.protocol.direction) + " (must be 1 or -1)");
      c.protocol.holding = r.i64() != 0;
      Relaxer::Progress& p = c.protocol.relaxer;
      const long long phase = r.i64();
      if (phase != static_cast<long long>(RelaxPhase::Dashpot) && phase != static_cast<long long>(RelaxPhase::Fire))
        r.fail("section PROT has an unknown relaxation phase " + std::to_string(phase));
      p.phase = static_cast<RelaxPhase>(phase);
      p.next_check = r.i64();
      p.interval = r.i64();
      p.force_scale = r.f64();
      p.fire.dt = r.f64();
      p.fire.dt_max = r.f64();
      p.fire.dt_min = r.f64();
      p.fire.alpha = r.f64();
      p.fire.positive_steps = r.i64();
      p.fire.resets = r.i64();
      p.fire.steps = r.i64();
      p.fire.since_reset = r.f64();
      break;
    }
    case 7: {
      const long long count = r.i64(), fields = r.i64();
      if (fields != kRowFields)
        r.fail("section ROWS has " + std::to_string(fields) + " fields per row, this version reads " +
               std::to_string(kRowFields));
      // Divide, not multiply: a huge count would wrap the product round to the size (a fuzzer found one).
      const unsigned long long row_bytes = static_cast<unsigned long long>(kRowFields) * 8ULL;
      if (count < 0 || r.left() % row_bytes != 0 || static_cast<unsigned long long>(count) != r.left() / row_bytes)
        r.fail("section ROWS holds " + std::to_string(r.left()) + " bytes, which does not fit " +
               std::to_string(count) + " rows");
      c.rows.reserve(static_cast<std::size_t>(count));
      for (long long i = 0; i < count; ++i) c.rows.push_back(read_row(r));
      break;
    }
  }
  r.finish();
  (void)source;
}

std::uint32_t le32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}
std::uint64_t le64(const char* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

std::uint64_t checkpoint_checksum(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a-64
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

Checkpoint make_checkpoint(const Experiment& e, const OutputSettings& output) {
  Checkpoint c;
  const World& w = e.world();
  // The format keeps a box without images: a sheared one would resume unsheared.
  if (w.box().lees_edwards)
    throw Error(ErrorKind::Output,
                "a sheared periodic cell (Lees-Edwards images) cannot be checkpointed: its shear would be lost on "
                "resume; checkpoint the state before it is strained");
  c.settings = e.settings();  // the one truth: live changes are in it (Experiment::set_parameter)
  c.settings.output = output;
  std::string& ic = c.settings.grains.initial_configuration;
  if (!ic.empty()) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(ic, ec);
    if (!ec) ic = abs.lexically_normal().string();
  }
  Settings as_toml = c.settings;  // TOML holds UTF-8 only; OUTP keeps the bytes
  for (const spec::SettingSpec& k : spec::table())
    if (k.type == spec::Type::String) k.text(as_toml) = utf8_or_marked(k.text(as_toml));
  c.scene_toml = scene_to_toml(as_toml);
  c.output = output;
  c.world = w.settings();
  c.state = w.state();
  c.box = w.box();
  c.counters = w.counters();
  c.protocol = e.protocol_state();
  c.rows = e.rows();
  return c;
}

std::string serialize_checkpoint(const Checkpoint& c) {
  Writer payload;
  for (unsigned i = 0; i < kSectionCount; ++i) {
    const std::string body = section_body(c, static_cast<int>(i));
    payload.raw(kSections[i], 4);
    payload.u64(body.size());
    payload.raw(body.data(), body.size());
  }
  const std::string& p = payload.bytes();
  Writer file;
  file.raw(kMagic, 8);
  file.u32(kCheckpointVersion);
  file.u32(kSectionCount);
  file.u64(p.size());
  file.raw(p.data(), p.size());
  file.u64(checkpoint_checksum(p.data(), p.size()));
  return std::move(file.bytes());
}

Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source) {
  const std::size_t size = bytes.size();
  if (size < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    corrupt(source, size < 8 ? "the file is " + std::to_string(size) + " bytes, too short for a checkpoint"
                             : "it does not start with \"GRANCKPT\": not a granular checkpoint");
  if (size < kHeaderBytes + 8)
    corrupt(source, "the file is " + std::to_string(size) + " bytes, shorter than a checkpoint's header and checksum");
  const std::uint32_t version = le32(bytes.data() + 8);
  if (version != kCheckpointVersion)
    throw Error(ErrorKind::Input, "checkpoint '" + source + "': format version " + std::to_string(version) +
                                      ", but this program reads version " + std::to_string(kCheckpointVersion) +
                                      ". Resume it with the granular version that wrote it, or run the scene again.");
  const std::uint32_t sections = le32(bytes.data() + 12);
  const std::uint64_t length = le64(bytes.data() + 16);
  if (length != size - kHeaderBytes - 8)
    corrupt(source, "the header announces " + std::to_string(length) + " bytes of data but the file holds " +
                        std::to_string(size - kHeaderBytes - 8) + (length > size - kHeaderBytes - 8 ? " (truncated)" : ""));
  if (sections != kSectionCount)
    corrupt(source, "the header announces " + std::to_string(sections) + " sections, version " +
                        std::to_string(kCheckpointVersion) + " has " + std::to_string(kSectionCount));
  const char* payload = bytes.data() + kHeaderBytes;
  const std::uint64_t stored = le64(payload + length), actual = checkpoint_checksum(payload, static_cast<std::size_t>(length));
  if (stored != actual) {
    corrupt(source, fmt::format("the checksum does not match (stored {:016x}, computed {:016x})", stored, actual));
  }

  Checkpoint c;
  std::size_t pos = 0;
  for (unsigned i = 0; i < kSectionCount; ++i) {
    if (length - pos < 12) corrupt(source, std::string("section ") + kSections[i] + " is missing (the data ends)");
    if (std::memcmp(payload + pos, kSections[i], 4) != 0)
      corrupt(source, "expected section " + std::string(kSections[i]) + " at offset " + std::to_string(kHeaderBytes + pos) +
                          ", found '" + std::string(payload + pos, 4) + "'");
    const std::uint64_t n = le64(payload + pos + 4);
    pos += 12;
    if (n > length - pos)
      corrupt(source, "section " + std::string(kSections[i]) + " announces " + std::to_string(n) + " bytes, only " +
                          std::to_string(length - pos) + " are left");
    Reader r(payload + pos, static_cast<std::size_t>(n), source, kSections[i]);
    read_section(c, static_cast<int>(i), r, source);
    pos += static_cast<std::size_t>(n);
  }
  if (pos != length) corrupt(source, std::to_string(length - pos) + " unexpected bytes after the last section");
  if (c.state.size() == 0) corrupt(source, "it holds no particles");
  // The checksum guards against damage, not against a file made to pass it: a
  // state no run can have reached (a NaN position, a negative radius) is refused
  // before it resumes into wrong numbers.
  {
    const State& st = c.state;
    // Every value finite; radii and masses > 0; inverse masses >= 0 (a wall
    // particle's is 0: it is driven, not pushed).
    enum class Sign { Any, Positive, NonNegative };
    const auto bad = [&](const Eigen::ArrayXd& a, const char* what, Sign sign) {
      for (Eigen::Index i = 0; i < a.size(); ++i)
        if (!std::isfinite(a[i]) || (sign == Sign::Positive && !(a[i] > 0.0)) ||
            (sign == Sign::NonNegative && a[i] < 0.0))
          corrupt(source, fmt::format("particle {} has {} = {} in section STAT, which no run produces", i, what,
                                      a[i]));
    };
    bad(st.x, "x", Sign::Any), bad(st.y, "y", Sign::Any), bad(st.vx, "vx", Sign::Any), bad(st.vy, "vy", Sign::Any);
    bad(st.fx, "fx", Sign::Any), bad(st.fy, "fy", Sign::Any);
    bad(st.radius, "radius", Sign::Positive), bad(st.mass, "mass", Sign::Positive);
    bad(st.inv_mass, "inv_mass", Sign::NonNegative);
    for (const double v : {c.box.width, c.box.height, c.box.y_bottom, c.box.y_top, c.box.wall_radius,
                           c.counters.time})
      if (!std::isfinite(v)) corrupt(source, fmt::format("the box or the clock holds {} (section BOX_ or CNTR)", v));
  }
  try {
    const Settings raw = c.settings;  // what OUTP held
    c.settings = parse_scene(c.scene_toml, "checkpoint '" + source + "' (scene)");
    c.settings.output = c.output;
    if (c.raw_strings) {
      c.settings.name = raw.name;
      c.settings.grains.initial_configuration = raw.grains.initial_configuration;
    }
  } catch (const Error& e) {
    throw Error(ErrorKind::Input, "checkpoint '" + source + "': its stored scene does not read back: " +
                                      std::string(e.what()) + " " + kFix);
  }
  return c;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  write_file_atomically(path, serialize_checkpoint(c),
                        "free some disk space or choose a writable path with --checkpoint PATH; an earlier checkpoint "
                        "there is left as it was",
                        "checkpoint");
}

Checkpoint read_checkpoint(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorKind::Input, "cannot read checkpoint '" + path + "': it is a folder (give the path of the .ckpt "
                                  "file that the interrupted run named)");
  // 64 GiB: beyond a checkpoint of the largest scene (10^7 grains), a bound for
  // what is not a file of a known length.
  const std::string bytes = read_input_file(path, "checkpoint",
                                            ". Check the path (granular prints it when a run is interrupted).",
                                            std::uint64_t{1} << 36);
  return parse_checkpoint(bytes, path);
}

std::unique_ptr<Experiment> resume(const Checkpoint& c) {
  auto e = std::make_unique<Experiment>(c.settings, c.state, c.box, c.counters, c.protocol, c.rows);
  const WorldSettings& now = e->world().settings();
  auto differs = [](const char* what, double stored, double derived) {
    return fmt::format("{} = {:.17g} when the checkpoint was written, {:.17g} now", what, stored, derived);
  };
  std::string problem;
  if (!same_bits(now.dt, c.world.dt)) problem = differs("dt", c.world.dt, now.dt);
  else if (!same_bits(now.law.k_n, c.world.law.k_n)) problem = differs("k_n", c.world.law.k_n, now.law.k_n);
  else if (!same_bits(now.law.gamma_n, c.world.law.gamma_n)) problem = differs("gamma_n", c.world.law.gamma_n, now.law.gamma_n);
  else if (!same_bits(now.skin, c.world.skin)) problem = differs("skin", c.world.skin, now.skin);
  else if (now.law.non_attractive != c.world.law.non_attractive || now.damping != c.world.damping ||
           now.contact_onset != c.world.contact_onset)
    problem = "the contact clamp, the damping velocity or the contact onset differs from when the checkpoint was written";
  if (!problem.empty()) {
    std::string msg = "resuming: the scene stored in the checkpoint no longer gives the same world (" + problem + ")";
    if (!c.settings.grains.initial_configuration.empty())
      msg += "; its grains.initial_configuration '" + c.settings.grains.initial_configuration +
             "' may have changed since. Restore that file, or run the scene again from the start.";
    else
      msg += ". Run the scene again from the start.";
    throw Error(ErrorKind::Input, msg);
  }
  return e;
}

}  // namespace granular
