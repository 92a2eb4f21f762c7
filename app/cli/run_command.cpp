// granular run: a scene's compression sweep without a window.
//
//   granular run SCENE [--set key=value]... [--seed N] [--out CSV] [--dump CSV]
//                      [--checkpoint PATH] [--trajectory DIR [--every K | --relaxed-only]
//                      [--format extxyz|vtk]] [--quiet]
//   granular run --resume CHECKPOINT [--out CSV] [--dump CSV] [--checkpoint PATH] [--quiet]
//
// Design note. The run is a loop over slices of a few thousand MD steps
// (Experiment::advance): between slices it writes the rows recorded meanwhile to
// the CSV (flushed, so nothing is lost when the run dies), redraws the progress and
// looks at the interrupt flag, which the SIGINT / SIGTERM handler only sets. When
// it is set, the checkpoint of this very step is written; the resumed run writes
// byte for byte the CSV that an uninterrupted run writes, and continues its
// trajectory (trajectory.hpp): slices end on the trajectory's frame steps, and the
// frames queued are on disk before the checkpoint is. Every output path is checked before the first step, so
// that an hour-long sweep does not die at its end on a typo in --dump.
//
// Testing aid (hidden from --help): --stop-after-steps K behaves exactly as if
// Ctrl-C came after K MD steps of this invocation: the checkpoint is written and
// the exit code is 130. The CLI tests use it to interrupt at a known step.
#include <fcntl.h>
#include <sys/stat.h>
#include <signal.h>

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "front_door.hpp"
#include "granular/checkpoint.hpp"
#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"
#include "granular/results_csv.hpp"
#include "granular/scene_file.hpp"
#include "granular/trajectory.hpp"
#include "progress.hpp"

namespace granular::app {
namespace {

namespace fs = std::filesystem;

// A slice is at most 4096 steps and about 4e6 particle-steps (a tenth of a second
// at the engine's speed), so Ctrl-C is answered within a second at 10^6 grains
// too; the rows do not depend on the slices (Determinism.SliceSizeDoesNotMatter).
constexpr long long kSliceSteps = 4096;
constexpr long long kSliceParticleSteps = 4'000'000;

// ---- interrupts: the handler only sets the flag; the loop acts between slices ----
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal flag must be lock-free");

// The first signal is kept; later ones change nothing. `timeout -s INT` signals
// the run and then its process group, so a second SIGINT often follows the first
// at once: with the default action restored it killed the run mid-save, exit 130
// and no checkpoint. The loop answers within a slice.
// While the scene is set up (placing 10^7 grains takes tens of seconds) there is
// no step to checkpoint and nothing to lose: the handler ends the run at once, with
// only async-signal-safe calls.
std::atomic<bool> g_setting_up{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the setup flag must be lock-free");

// The results CSV this run created and has not begun (unlinked by the handler).
const char* volatile g_unbegun_csv = nullptr;

[[noreturn]] void exit_during_setup() {
  if (const char* p = g_unbegun_csv) ::unlink(p);
  static const char msg[] =
      "\ngranular: interrupted while setting up the scene: no step had run, so there is no checkpoint "
      "(run it again to start over).\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, msg, sizeof msg - 1);
  _exit(kExitInterruptedSetup);
}

void on_signal(int sig) {
  if (g_setting_up.load(std::memory_order_relaxed)) exit_during_setup();
  int none = 0;
  g_signal.compare_exchange_strong(none, sig, std::memory_order_relaxed);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct RunOptions {
  std::string scene;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool has_seed = false;
  std::string out, dump, checkpoint, resume;
  std::string trajectory, format;
  long long every = -1;  // -1: not given
  int threads = 0;       // --threads: engine.threads (0: the scene's)
  bool relaxed_only = false;
  bool quiet = false;
  long long stop_after_steps = -1;  // testing aid: as if Ctrl-C came after K steps
};



std::string fixed4(double v) { return fmt::format("{:.4f}", v); }

// --format's choices: output.trajectory_format's names (settings.hpp).
std::vector<const char*> trajectory_format_names() {
  std::vector<const char*> names;
  for (const EnumName<TrajectoryFormat>& n : enum_names<TrajectoryFormat>) names.push_back(n.name);
  return names;
}

// The results CSV: every row flushed as it is written, every write checked, and
// only whole rows on disk: a write that fails (a full disk) is cut back to the
// last whole row. The file is locked (a POSIX write lock, gone with the process
// however it ends) from before the scene is set up, so a second run given the same
// CSV is refused at once, naming the first, instead of interleaving rows with it;
// it is emptied only when the sweep begins.
class ResultsFile {
 public:
  explicit ResultsFile(const std::string& path) : path_(path) {
    struct stat before {};
    created_ = ::stat(path.c_str(), &before) != 0 && errno == ENOENT;
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0)
      throw Error(ErrorKind::Output, "cannot write the results CSV '" + path + "': " + std::strerror(errno) +
                                         ". Choose a writable path with --out CSV.");
    struct stat st {};
    regular_ = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);  // not /dev/stdout or a pipe
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    if (regular_ && fcntl(fd, F_SETLK, &lock) != 0) {
      struct flock holder {};
      holder.l_type = F_WRLCK;
      holder.l_whence = SEEK_SET;
      const bool known = fcntl(fd, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
      ::close(fd);
      throw Error(ErrorKind::Output,
                  "the results CSV '" + path + "' is being written by another granular run" +
                      (known ? " (pid " + std::to_string(holder.l_pid) + ")" : std::string()) +
                      ": wait for it to end, or choose another path with --out CSV.");
    }
    fd_ = fd;
  }
  // A run that ends before its sweep began leaves no empty file it made.
  ~ResultsFile() {
    if (fd_ >= 0) ::close(fd_);
    if (created_ && !begun_) ::unlink(path_.c_str());
  }
  bool created() const { return created_; }
  const std::string& path() const { return path_; }
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;
  // Empties the file (whatever an earlier run left there) for this run's rows.
  void begin() {
    begun_ = true;
    if (regular_ && ftruncate(fd_, 0) != 0) fail(errno);
  }
  // One row, straight to the file (no stdio buffer that could still hold part of
  // it when the disk fills).
  void line(const std::string& s) {
    const std::string text = s + "\n";
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int err = n < 0 ? errno : ENOSPC;
        if (regular_ && ftruncate(fd_, whole_) == 0) ::lseek(fd_, whole_, SEEK_SET);
        fail(err);
      }
      done += static_cast<std::size_t>(n);
    }
    whole_ += static_cast<off_t>(text.size());
    ++lines_;
  }
  long long rows() const { return lines_ > 0 ? lines_ - 1 : 0; }

 private:
  [[noreturn]] void fail(int err) const {
    throw Error(ErrorKind::Output, "writing the results CSV '" + path_ + "' failed: " + std::strerror(err) +
                                       "; it keeps the " + std::to_string(rows()) +
                                       " whole rows written before. Free some disk space or choose another path "
                                       "with --out CSV.");
  }
  std::string path_;
  int fd_ = -1;
  bool regular_ = false;
  bool created_ = false, begun_ = false;
  off_t whole_ = 0;  // bytes of whole lines on disk
  long long lines_ = 0;
};

// The folder an interrupted run was started in, when it differs from this one and
// can be told: its checkpoint lies where it goes by default, beside the CSV as
// CSV.ckpt. The checkpoint keeps the paths as given (relative to that folder); a
// resume from elsewhere wrote a new CSV there and left the interrupted one
// partial (issue 31, item 6).
std::optional<fs::path> interrupted_run_folder(const std::string& checkpoint, const std::string& csv) {
  const fs::path rel = fs::path(csv).lexically_normal();
  if (csv.empty() || rel.is_absolute()) return std::nullopt;
  std::error_code ec;
  const fs::path ckpt = fs::absolute(checkpoint, ec).lexically_normal();
  if (ec || ckpt.filename().string() != rel.filename().string() + ".ckpt") return std::nullopt;
  fs::path folder = ckpt.parent_path();
  // Strip CSV's own folders (out/ of out/r.csv) from the end of the checkpoint's.
  const fs::path csv_folder = rel.parent_path();
  std::vector<fs::path> parts(csv_folder.begin(), csv_folder.end());
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (*it == "." || it->empty()) continue;
    if (*it == ".." || folder.filename() != *it) return std::nullopt;
    folder = folder.parent_path();
  }
  if (fs::equivalent(folder, fs::current_path(), ec)) return std::nullopt;
  return folder;
}

// What a sweep runs and where it writes: the scene's, or the checkpoint's, with
// the outputs the options name.
struct SweepPlan {
  std::optional<Checkpoint> from;
  Settings settings;
  OutputSettings output;
  std::string checkpoint_path;
};

// An exit code when the options cannot go together, else none.
std::optional<int> refuse_options(const RunOptions& o) {
  if (o.resume.empty() && o.scene.empty()) {
    std::cerr << "granular: error: give a SCENE (a scene .toml file or a preset: " << join(preset_names(), ", ")
              << "), or --resume CHECKPOINT to continue an interrupted run.\n";
    return kExitUsage;
  }
  if (!o.resume.empty() && (!o.scene.empty() || !o.sets.empty() || o.has_seed || o.threads > 0)) {
    std::cerr << "granular: error: --resume takes the scene from the checkpoint: drop SCENE, --set, --seed and "
                 "--threads (a changed scene, or another thread count, could not continue the same run).\n";
    return kExitUsage;
  }
  return std::nullopt;
}

// The scene, fresh or from a checkpoint. Throws Error.
SweepPlan read_plan(const RunOptions& o) {
  SweepPlan p;
  if (!o.resume.empty()) {
    p.from = read_checkpoint(o.resume);
    p.settings = p.from->settings;
    p.output = p.from->output;
    if (const auto folder = interrupted_run_folder(o.resume, p.output.csv)) {
      for (std::string* path : {&p.output.csv, &p.output.dump, &p.output.trajectory})
        if (!path->empty() && fs::path(*path).is_relative()) *path = (*folder / *path).lexically_normal().string();
      if (!o.quiet && o.out.empty())
        std::cerr << "granular: resuming in another folder: the rows go on in " << p.output.csv
                  << ", where the interrupted run wrote them\n";
    }
  } else {
    std::vector<std::string> sets = o.sets;
    if (o.threads > 0) sets.push_back("engine.threads=" + std::to_string(o.threads));
    p.settings = resolve_scene(o.scene, sets, o.has_seed ? std::optional<std::uint64_t>(o.seed) : std::nullopt);
    p.output = p.settings.output;
  }
  return p;
}

// The outputs as the options change the scene's; an exit code when a scene's own
// output lies outside the folder or a trajectory option has no folder.
std::optional<int> apply_output_options(const RunOptions& o, SweepPlan& p) {
  OutputSettings& output = p.output;
  if (!p.from) {  // a checkpoint's paths were checked when its run began
    const std::pair<const char*, std::pair<std::string, std::string>> from_scene[] = {
        {"output.csv", {o.out.empty() ? output.csv : "", "--out CSV"}},
        {"output.dump", {o.dump.empty() ? output.dump : "", "--dump CSV"}},
        {"output.trajectory", {o.trajectory.empty() ? output.trajectory : "", "--trajectory DIR"}}};
    for (const auto& [key, path_option] : from_scene)
      if (const std::string why = scene_output_problem(key, path_option.first, path_option.second); !why.empty()) {
        print_error(why + ".");
        return static_cast<int>(ErrorKind::Scene);
      }
  }
  if (!o.out.empty()) output.csv = o.out;
  if (!o.dump.empty()) output.dump = o.dump;
  if (!o.trajectory.empty()) output.trajectory = o.trajectory;
  if (!o.format.empty()) output.trajectory_format = *enum_from_name<TrajectoryFormat>(o.format);  // checked by --format
  if (o.every > 0) output.trajectory_every = o.every;
  if (o.relaxed_only) output.trajectory_every = 0;
  if (output.trajectory.empty() && (!o.format.empty() || o.every > 0 || o.relaxed_only)) {
    std::cerr << "granular: error: --format, --every and --relaxed-only choose how the trajectory is written: give "
                 "its folder too, --trajectory DIR.\n";
    return kExitUsage;
  }
  p.settings.output = output;
  p.checkpoint_path = !o.checkpoint.empty() ? o.checkpoint : output.csv + ".ckpt";
  return std::nullopt;
}

// An exit code unless every output may be written, before the first step.
std::optional<int> refuse_outputs(const RunOptions& o, const SweepPlan& p) {
  const OutputSettings& output = p.output;
  // No output over an input or another output (issue 31, item 3). The checkpoint
  // resumed from may be written again: it was read whole.
  std::vector<FileRole> files = scene_inputs(o.scene, p.settings);
  files.push_back({"--out (the results CSV)", output.csv, true});
  files.push_back({"--dump (the final configuration)", output.dump, true});
  std::vector<FileRole> with_resumed = files;
  with_resumed.push_back({"the checkpoint resumed from", o.resume, false});
  files.push_back({"--checkpoint (the checkpoint)", p.checkpoint_path, true});
  for (const auto& set : {files, with_resumed})
    if (const std::string why = same_file_problem(set); !why.empty()) {
      print_error(why);
      return kExitUsage;
    }
  struct Target {
    const char *what, *option;
    std::string path;
    bool needs_folder;
  };
  for (const Target& t : {Target{"the results CSV", "--out CSV (or output.csv in the scene)", output.csv, false},
                          Target{"the final configuration", "--dump CSV (or output.dump in the scene)", output.dump, true},
                          Target{"the checkpoint", "--checkpoint PATH", p.checkpoint_path, true}}) {
    if (t.path.empty()) continue;
    const std::string why = output_problem(t.path, t.needs_folder);
    if (!why.empty()) {
      std::cerr << "granular: error: cannot write " << t.what << " '" << t.path << "': " << why
                << ". Create the folder or fix its permissions, or choose another path with " << t.option << ".\n";
      return static_cast<int>(ErrorKind::Output);
    }
  }
  return std::nullopt;
}

// The experiment, built or resumed while a signal ends the program at once (and
// removes the results CSV it has not begun). Throws Error.
std::unique_ptr<Experiment> set_up_experiment(const RunOptions& o, const SweepPlan& p) {
  if (!o.quiet && !p.from && p.settings.grains.initial_configuration.empty() && p.settings.grains.count >= 100'000)
    std::cerr << "granular: placing " << p.settings.grains.count << " grains (Ctrl-C stops at once)\n";
  g_setting_up.store(true);
  if (g_signal.load() != 0) exit_during_setup();  // a signal came before the flag was up
  struct SetUpOver {  // also when the set-up throws
    ~SetUpOver() {
      g_setting_up.store(false);
      g_unbegun_csv = nullptr;
    }
  } over;
  if (p.from) return resume(*p.from);
  return std::make_unique<Experiment>(p.settings);
}

// A signal or --stop-after-steps: the frames so far and a checkpoint on disk, and
// how to go on.
int stop_with_checkpoint(const SweepPlan& p, int sig, Experiment& e, const ResultsFile& csv,
                         TrajectoryWriter* trajectory) {
  if (sig != 0 && e.world().state().size() >= 100'000)  // a large state takes a moment to save
    std::cerr << "granular: stopping: saving the checkpoint of " << e.world().state().size() << " particles\n";
  // Every frame up to this step on disk first; a frame that could not be
  // written does not cost the checkpoint.
  if (trajectory) {
    try {
      trajectory->finish();
    } catch (const Error& err) {
      print_error(err.what());
    }
  }
  write_checkpoint(p.checkpoint_path, make_checkpoint(e, p.output));
  const char* why = sig == SIGTERM  ? "terminated (SIGTERM)"
                    : sig != 0      ? "interrupted (Ctrl-C)"
                                    : "stopped by --stop-after-steps (as if Ctrl-C)";
  std::cerr << "granular: " << why << " at step " << e.world().steps() << ", nu = " << fixed4(e.nu()) << ".\n"
            << "granular: checkpoint written to " << p.checkpoint_path << "; the " << csv.rows()
            << " rows so far are in " << p.output.csv << ".\n"
            << "granular: to continue: granular run --resume " << shell_quote(p.checkpoint_path) << "\n";
  return kExitInterrupted;
}

// The nu of the last relaxed state: the row's, or during the unrecorded approach
// the grid point the walls are at (progress says the approach once); NaN inside
// a relaxation.
double relaxed_nu(const Experiment& e, const std::vector<Measurement>& rows) {
  if (!rows.empty()) return rows.back().nu;
  if (e.settings().protocol.step_unit == StepUnit::PackingFraction && e.protocol_state().grid_index < 0)
    return e.nu();
  return std::numeric_limits<double>::quiet_NaN();
}

// The sweep from where the experiment is to its end, a row per relaxed state
// written as it is recorded, then the final configuration and the report.
// Throws Error.
int sweep(const RunOptions& o, const SweepPlan& p, Experiment& e, ResultsFile& csv, TrajectoryWriter* trajectory) {
  const OutputSettings& output = p.output;
  const long long frame_every = trajectory ? output.trajectory_every : 0;
  csv.begin();
  csv.line(results_header());
  for (const Measurement& m : e.rows()) csv.line(results_row(m));  // a resumed run rewrites its rows
  Progress progress(!o.quiet, e);
  double last_z = e.rows().empty() ? -1.0 : e.rows().back().z;
  const long long first_step = e.world().steps();
  bool stop_requested = false;
  // The first frame of a fresh trajectory: the state the sweep starts from.
  if (frame_every > 0 && !p.from) trajectory->write_frame(capture_frame(e.world(), false), false);

  while (!e.done()) {
    const long long done_here = e.world().steps() - first_step;
    if (o.stop_after_steps >= 0 && done_here >= o.stop_after_steps) stop_requested = true;
    const int sig = g_signal.load(std::memory_order_relaxed);
    if (sig != 0 || stop_requested) {
      progress.finish();
      return stop_with_checkpoint(p, sig, e, csv, trajectory);
    }
    long long slice = std::clamp(kSliceParticleSteps / std::max(1, e.world().state().size()), 1LL, kSliceSteps);
    if (o.stop_after_steps >= 0) slice = std::min(slice, o.stop_after_steps - done_here);
    if (frame_every > 0) slice = std::min(slice, frame_every - e.world().steps() % frame_every);
    // Each row goes to the file as it is recorded, so a divergence later in the
    // slice loses none of them.
    const std::vector<Measurement> rows = e.advance(slice, [&](const Measurement& m, const World& w) {
      csv.line(results_row(m));
      last_z = m.z;
      if (!trajectory) return;
      if (frame_every == 0) trajectory->write_frame(capture_frame(w, true), true);
      else trajectory->write_network(capture_frame(w, true));
    });
    if (frame_every > 0 && e.world().steps() % frame_every == 0)
      trajectory->write_frame(capture_frame(e.world(), false), false);
    progress.update(e, csv.rows(), last_z, relaxed_nu(e, rows), !rows.empty());
  }
  progress.finish();

  if (!output.dump.empty()) write_configuration(output.dump, e.world().state());
  if (trajectory) trajectory->finish();
  if (!o.quiet) {
    std::cerr << "granular: " << csv.rows() << " rows written to " << output.csv;
    if (!output.dump.empty()) std::cerr << "; final configuration in " << output.dump;
    if (trajectory)
      std::cerr << "; " << trajectory->frames() << " trajectory frames and " << trajectory->networks()
                << " force networks in " << trajectory->dir();
    std::cerr << "\n";
  }
  NuCOptions nopt;
  nopt.periodic = e.settings().box.boundary == Boundary::Periodic;
  std::cout << estimate_nu_c(e.rows(), nopt).summary << "\n";
  return kExitOk;
}

// `granular run`. An Error before the sweep is its message and exit code
// (guarded(), front_door.hpp); one during it also says where the rows are.
int run_sweep(const RunOptions& o) {
  g_signal.store(0);
  install_signal_handlers();
  if (const auto refused = refuse_options(o)) return *refused;
  SweepPlan p = read_plan(o);
  if (const auto refused = apply_output_options(o, p)) return *refused;
  if (const auto refused = refuse_outputs(o, p)) return *refused;

  ResultsFile csv(p.output.csv);  // locked before the setup
  if (csv.created()) g_unbegun_csv = csv.path().c_str();
  std::unique_ptr<TrajectoryWriter> trajectory;  // its folder checked before the setup too
  if (!p.output.trajectory.empty())
    trajectory = std::make_unique<TrajectoryWriter>(p.output.trajectory, p.output.trajectory_format,
                                                    p.from ? p.from->counters.steps : -1);
  const std::unique_ptr<Experiment> e = set_up_experiment(o, p);
  for (const std::string& w : e->warnings()) std::cerr << "granular: warning: " << w << "\n";
  if (p.from && !o.quiet)
    std::cerr << "granular: resuming '" << e->settings().name << "' from " << o.resume << " at step "
              << e->world().steps() << " (nu = " << fixed4(e->nu()) << ", " << e->rows().size() << " rows so far)\n";

  try {
    return sweep(o, p, *e, csv, trajectory.get());
  } catch (const Error& err) {
    print_error(err.what());
    if (err.kind() == ErrorKind::Divergence || err.kind() == ErrorKind::Relaxation)
      std::cerr << "granular: error: the " << e->rows().size() << " rows recorded before are in " << p.output.csv
                << ".\n";
    return err.exit_code();
  }
}

// CLI11 2.1 has no App::usage(): the usage line of `granular run` comes from here.
class RunFormatter : public CLI::Formatter {
 public:
  std::string make_usage(const CLI::App*, std::string) const override {
    return "Usage: granular run SCENE [--set KEY=VALUE]... [--seed N] [--out CSV] [--dump CSV]\n"
           "                         [--checkpoint PATH] [--trajectory DIR [--every K | --relaxed-only]\n"
           "                         [--format extxyz|vtk]] [--threads T] [--quiet]\n"
           "       granular run --resume CHECKPOINT [--out CSV] [--dump CSV] [--checkpoint PATH] [--quiet]\n";
  }
};

}  // namespace

void register_run_command(CLI::App& app, Selected& selected) {
  auto o = std::make_shared<RunOptions>();
  auto* sub = app.add_subcommand("run", "Run a scene's compression sweep and write one CSV row per relaxed state");
  sub->formatter(std::make_shared<RunFormatter>());
  sub->add_option("scene", o->scene,
                                "Scene: a TOML file, or a preset's name when no such file exists (" +
                                    join(preset_names(), ", ") + ")")
                    ->type_name("SCENE");
  sub->add_option("--set", o->sets,
                              "Override a scene key, dotted as in the file (--set protocol.nu_end=0.8); repeatable")
                  ->type_name("KEY=VALUE")
                  ->allow_extra_args(false);
  auto* seed = add_seed_option(*sub, o->seed);
  sub->add_option("--out", o->out, "Results CSV, one row per relaxed state (overrides output.csv)")->type_name("CSV");
  sub->add_option("--dump", o->dump, "Write the final configuration here (a CSV that grains.initial_configuration reads)")
      ->type_name("CSV");
  sub->add_option("--checkpoint", o->checkpoint,
                  "Where Ctrl-C writes the checkpoint (default: the results CSV's path + .ckpt)")
      ->type_name("PATH");
  add_threads_option(*sub, o->threads);
  sub->add_option("--trajectory", o->trajectory,
                  "Write trajectory frames into this folder (made if missing; output.trajectory): one file per "
                  "frame, and the force network of each relaxed state as LAMMPS dump local")
      ->type_name("DIR");
  auto* every = sub->add_option("--every", o->every, "A trajectory frame every K MD steps (output.trajectory_every)")
                    ->type_name("K")
                    ->check(
                        [](const std::string& v) {
                          long long k = 0;
                          const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), k);
                          return ec == std::errc() && end == v.data() + v.size() && k > 0
                                     ? std::string()
                                     : "'" + v + "' must be a whole number of MD steps >= 1, e.g. --every 100 "
                                                 "(or --relaxed-only for a frame per relaxed state)";
                        },
                        "STEPS");
  auto* relaxed = sub->add_flag("--relaxed-only", o->relaxed_only,
                                "A trajectory frame per relaxed state, the default (output.trajectory_every = 0)");
  relaxed->excludes(every);
  sub->add_option("--format", o->format,
                  "Trajectory format: extxyz (OVITO, ASE; the default) or vtk (ParaView: .vtp frames and a .pvd "
                  "index) (output.trajectory_format)")
      ->type_name("FORMAT")
      ->check(CLI::IsMember(trajectory_format_names()));
  sub->add_flag("-q,--quiet", o->quiet, "No progress on stderr (warnings and errors still go there)");
  sub->add_option("--resume", o->resume,
                                     "Continue an interrupted run from its checkpoint; the scene and the output paths "
                                     "come from the checkpoint")
                         ->type_name("CHECKPOINT");
  // Testing aid, hidden (empty group): behave as if Ctrl-C came after K steps.
  sub->add_option("--stop-after-steps", o->stop_after_steps, "")->group("")->type_name("K");
  sub->footer(std::string(kExitCodeHelp) +
              "\nCtrl-C writes a checkpoint and prints the command that continues the run: "
              "granular run --resume PATH.\nAt the end the run prints nu_c, from the onset of the rattler-free Z and "
              "from a pressure fit.");
  sub->callback([&selected, o, seed] {
    o->has_seed = seed->count() > 0;
    selected = [o] { return guarded([o] { return run_sweep(*o); }); };
  });
}

}  // namespace granular::app
