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
#include <type_traits>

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

// Every Measurement field is 8 bytes and in the table (measurement.hpp); this
// catches a field added to the struct but not to the table.
static_assert(sizeof(Measurement) == 28 * 8, "Measurement changed: update measurement_fields() and kCheckpointVersion");

// One particle's record in STAT: a double from each of these columns, then its kind byte.
constexpr Eigen::ArrayXd State::*kParticleColumns[] = {&State::x,  &State::y,  &State::vx,     &State::vy,
                                                        &State::fx, &State::fy, &State::radius, &State::mass,
                                                        &State::inv_mass};
constexpr std::uint64_t kParticleRecordBytes = std::size(kParticleColumns) * sizeof(double) + sizeof(GrainKind);
static_assert(kParticleRecordBytes == 9 * 8 + 1, "STAT's particle record changed: bump kCheckpointVersion");

// How version 2 grew: fields are only ever added at the end of a section, a group
// at a time, and every file is written with all of them. A reader that finds the
// section ended where a group begins has a file from before the group and keeps its
// defaults (so do the later groups of that section); a group that begins must be
// whole. The groups, oldest first, and the change that added each:
enum class Added {
  Names,         // OUTP: name, grains.initial_configuration as bytes (issue 11: names that are not UTF-8)
  Trajectory,    // OUTP: trajectory folder, format, interval (issue 14: output.trajectory)
  ContactOnset,  // WRLD: contact onset (issue 28: time.contact_onset)
};

// ---- writing: explicit little-endian bytes, whatever the host ----
class Writer {
 public:
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void raw(const char* p, std::size_t n) { buf_.append(p, n); }
  std::string& bytes() { return buf_; }

  // The fields of a section (the section functions below): the same calls as
  // Reader's. A field's type picks its encoding; a bool is an int64 0 or 1.
  void field(long long v) { u64(static_cast<std::uint64_t>(v)); }
  void field(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void field(bool v) { field(v ? 1LL : 0LL); }
  void field(const std::string& s) {
    u64(s.size());
    buf_.append(s);
  }
  template <class... T>
  void fields(const T&... v) {
    (field(v), ...);
  }
  template <class E>
  void enumeration(E v, const char* /*what*/) {
    field(static_cast<long long>(v));
  }
  void column(const Eigen::ArrayXd& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) field(a[i]);
  }
  void grain_kind(GrainKind k, std::size_t /*particle*/) { buf_.push_back(static_cast<char>(k)); }
  static bool has(Added) { return true; }
  template <class Message>
  static void require(bool, Message&&) {}

 private:
  std::string buf_;
};

// Whether a stored integer is one of E's values (its table, enum_names.hpp).
template <NamedEnum E>
bool known_value(long long v) {
  return is_enum_value<E>(v);
}

// ---- reading: every read bounds-checked; a short read is a truncated section ----
class Reader {
 public:
  Reader(const char* p, std::size_t n, const std::string& source, const std::string& section)
      : p_(p), n_(n), source_(source), section_(section) {}
  std::size_t left() const { return n_ - pos_; }
  void finish() const {
    if (pos_ != n_) fail("section " + section_ + " is " + std::to_string(n_) + " bytes but its content ends after " + std::to_string(pos_));
  }
  [[noreturn]] void fail(const std::string& what) const;

  // The fields of a section: the same calls as Writer's, each value checked where
  // a file could hold one that no run writes.
  void field(long long& v) { v = static_cast<long long>(u64()); }
  void field(double& v) {
    const std::uint64_t bits = u64();
    std::memcpy(&v, &bits, 8);
  }
  void field(bool& v) {
    long long i = 0;
    field(i);
    v = i != 0;
  }
  void field(std::string& s) {
    const std::uint64_t len = u64();
    need(len);
    s.assign(p_ + pos_, static_cast<std::size_t>(len));
    pos_ += static_cast<std::size_t>(len);
  }
  template <class... T>
  void fields(T&... v) {
    (field(v), ...);
  }
  template <class E>
  void enumeration(E& v, const char* what) {
    long long i = 0;
    field(i);
    if (!known_value<E>(i)) fail("section " + section_ + " has an unknown " + what + " " + std::to_string(i));
    v = static_cast<E>(i);
  }
  void column(Eigen::ArrayXd& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) field(a[i]);
  }
  void grain_kind(GrainKind& k, std::size_t particle) {
    need(1);
    const auto b = static_cast<unsigned char>(p_[pos_++]);
    if (b > 2) fail("section " + section_ + ": particle " + std::to_string(particle) + " has an unknown kind " + std::to_string(b));
    k = static_cast<GrainKind>(b);
  }
  // Added: present unless the section has ended (an older file).
  bool has(Added) const { return left() > 0; }
  template <class Message>
  void require(bool ok, Message&& message) const {
    if (!ok) fail(message());
  }

 private:
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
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

template <class IO>
constexpr bool kReads = std::is_same_v<std::remove_cvref_t<IO>, Reader>;

const char* kFix =
    "The file is truncated or corrupt (or not a checkpoint): use another checkpoint, or run the scene again from "
    "the start.";

[[noreturn]] void corrupt(const std::string& source, const std::string& what) {
  throw Error(ErrorKind::Input, "checkpoint '" + source + "': " + what + ". " + kFix);
}

void Reader::fail(const std::string& what) const { corrupt(source_, what); }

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

// ---- the sections: each lists its fields once, in file order, as calls on an IO
// that is a Writer when saving and a Reader when loading, so the two directions
// cannot disagree on a field's place or type. `c` is const when writing. ----

constexpr auto kSceneSection = [](auto& io, auto& c) { io.field(c.scene_toml); };

constexpr auto kOutputSection = [](auto& io, auto& c) {
  io.fields(c.output.csv, c.output.dump);
  if (!io.has(Added::Names)) return;
  io.fields(c.settings.name, c.settings.grains.initial_configuration);
  if constexpr (kReads<decltype(io)>) c.raw_strings = true;
  if (!io.has(Added::Trajectory)) return;
  io.field(c.output.trajectory);
  io.enumeration(c.output.trajectory_format, "trajectory format");
  io.field(c.output.trajectory_every);
  io.require(c.output.trajectory_every >= 0, [&] {
    return "section OUTP has a negative trajectory interval " + std::to_string(c.output.trajectory_every);
  });
};

constexpr auto kWorldSection = [](auto& io, auto& c) {
  auto& w = c.world;
  io.fields(w.dt, w.law.k_n, w.law.gamma_n, w.law.non_attractive);
  io.enumeration(w.damping, "damping velocity");
  io.field(w.skin);
  if (!io.has(Added::ContactOnset)) return;
  io.enumeration(w.contact_onset, "contact onset");
};

constexpr auto kStateSection = [](auto& io, auto& c) {
  auto& s = c.state;
  long long n = s.size(), n_free = s.n_free;
  io.fields(n, n_free);
  if constexpr (kReads<decltype(io)>) {
    // Check the counts against the bytes before allocating.
    const std::size_t left = io.left();
    io.require(n >= 0 && n_free >= 0 && n_free <= n && left % kParticleRecordBytes == 0 &&
                   static_cast<unsigned long long>(n) == left / kParticleRecordBytes,
               [&] {
                 return "section STAT holds " + std::to_string(left) + " bytes of particle data, which does not fit " +
                        std::to_string(n) + " particles (" + std::to_string(n_free) + " free)";
               });
    s.resize(static_cast<int>(n));
    s.n_free = static_cast<int>(n_free);
    s.kind.resize(static_cast<std::size_t>(n));
  }
  for (const auto column : kParticleColumns) io.column(s.*column);
  for (std::size_t i = 0; i < s.kind.size(); ++i) {
    io.grain_kind(s.kind[i], i);
    const bool free = s.kind[i] == GrainKind::Free;
    io.require(free == (static_cast<long long>(i) < n_free), [&] {
      return "section STAT: particle " + std::to_string(i) + " is " + (free ? "free" : "a wall particle") +
             ", but free grains must come first (" + std::to_string(n_free) + " of them)";
    });
  }
};

constexpr auto kBoxSection = [](auto& io, auto& c) {
  auto& b = c.box;
  io.fields(b.periodic_y, b.width, b.height, b.y_bottom, b.y_top, b.wall_radius);
};

constexpr auto kCountersSection = [](auto& io, auto& c) {
  auto& k = c.counters;
  io.fields(k.time, k.steps, k.ledger.initial, k.ledger.external_work, k.ledger.dissipated, k.ledger.kinetic,
            k.ledger.potential, k.last_dissipation);
};

constexpr auto kProtocolSection = [](auto& io, auto& c) {
  auto& p = c.protocol;
  io.fields(p.grid_index, p.relax_steps, p.rows_recorded, p.done, p.direction);
  io.require(p.direction == 1 || p.direction == -1, [&] {
    return "section PROT has a sweep direction of " + std::to_string(p.direction) + " (must be 1 or -1)";
  });
  io.field(p.holding);
  auto& r = p.relaxer;
  io.enumeration(r.phase, "relaxation phase");
  io.fields(r.next_check, r.interval, r.force_scale, r.fire.dt, r.fire.dt_max, r.fire.dt_min, r.fire.alpha,
            r.fire.positive_steps, r.fire.resets, r.fire.steps, r.fire.since_reset);
};

// Every Measurement field in the table's order (measurement.hpp): a field added
// there is saved without another edit here (but the version must be bumped).
constexpr auto kRowsSection = [](auto& io, auto& c) {
  long long count = static_cast<long long>(c.rows.size()), per_row = kRowFields;
  io.fields(count, per_row);
  if constexpr (kReads<decltype(io)>) {
    io.require(per_row == kRowFields, [&] {
      return "section ROWS has " + std::to_string(per_row) + " fields per row, this version reads " +
             std::to_string(kRowFields);
    });
    // Divide, not multiply: a huge count would wrap the product round to the size (a fuzzer found one).
    const unsigned long long row_bytes = static_cast<unsigned long long>(kRowFields) * 8ULL;
    const std::size_t left = io.left();
    io.require(count >= 0 && left % row_bytes == 0 && static_cast<unsigned long long>(count) == left / row_bytes,
               [&] {
                 return "section ROWS holds " + std::to_string(left) + " bytes, which does not fit " +
                        std::to_string(count) + " rows";
               });
    c.rows.resize(static_cast<std::size_t>(count));
  }
  for (auto& m : c.rows)
    for (const MeasurementField& f : measurement_fields()) {
      if (f.real) io.field(m.*f.real);
      else io.field(m.*f.integer);
    }
};

// The file's sections in file order: a tag and the one field list that both
// directions run.
struct Section {
  const char* tag;  // 4 ASCII bytes
  void (*write)(Writer&, const Checkpoint&);
  void (*read)(Reader&, Checkpoint&);
};

template <const auto& Fields>
constexpr Section section(const char* tag) {
  return {tag, [](Writer& w, const Checkpoint& c) { Fields(w, c); }, [](Reader& r, Checkpoint& c) { Fields(r, c); }};
}

constexpr Section kSections[] = {
    section<kSceneSection>("SCEN"),    section<kOutputSection>("OUTP"),   section<kWorldSection>("WRLD"),
    section<kStateSection>("STAT"),    section<kBoxSection>("BOX_"),      section<kCountersSection>("CNTR"),
    section<kProtocolSection>("PROT"), section<kRowsSection>("ROWS"),
};
constexpr unsigned kSectionCount = std::size(kSections);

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
  for (const Section& section : kSections) {
    Writer body;
    section.write(body, c);
    payload.raw(section.tag, 4);
    payload.u64(body.bytes().size());
    payload.raw(body.bytes().data(), body.bytes().size());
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
  for (const Section& section : kSections) {
    const std::string tag = section.tag;
    if (length - pos < 12) corrupt(source, "section " + tag + " is missing (the data ends)");
    if (std::memcmp(payload + pos, section.tag, 4) != 0)
      corrupt(source, "expected section " + tag + " at offset " + std::to_string(kHeaderBytes + pos) +
                          ", found '" + std::string(payload + pos, 4) + "'");
    const std::uint64_t n = le64(payload + pos + 4);
    pos += 12;
    if (n > length - pos)
      corrupt(source, "section " + tag + " announces " + std::to_string(n) + " bytes, only " +
                          std::to_string(length - pos) + " are left");
    Reader r(payload + pos, static_cast<std::size_t>(n), source, tag);
    section.read(r, c);
    r.finish();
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
