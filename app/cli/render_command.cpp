// granular render SCENE --out DIR: runs a scene's experiment without a display
// and writes PNG pictures of chosen moments (every relaxed state, every K steps,
// or the relaxed states nearest given packing fractions), optionally an MP4.
//
// Design note. Pictures of relaxed states are drawn from the world as it is when
// the row is recorded, before the compression that follows (Experiment::advance's
// observer), so they show exactly the state the CSV row describes.
#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/presets.hpp"
#include "granular/rest.hpp"
#include "granular/scene_file.hpp"
#include "granular/snapshot.hpp"
#include "render/headless.hpp"
#include "render/png_io.hpp"
#include "render/process.hpp"
#include "render/render_error.hpp"
#include "render/video.hpp"
#include "cli/exit_codes.hpp"
#include "cli/front_door.hpp"

namespace granular::app {

namespace {

namespace fs = std::filesystem;
using render::ColorBy;

constexpr int kUsageExit = 2;  // a bad option value, like a bad scene (ErrorKind::Scene)

struct RenderArgs {
  std::string scene;
  std::string out;
  std::string size = "1920x1080";
  bool every_relaxed = false;
  long long every = 0;
  std::vector<double> at_nu;
  std::string colormap = "viridis";
  std::string force_scale = "auto";
  std::string color_by = "none";
  std::vector<std::string> sets;
  int threads = 0;  // --threads: engine.threads
  bool mp4 = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool parse_size(const std::string& text, int& w, int& h) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    const long long lw = std::stoll(text.substr(0, x), &a);
    const long long lh = std::stoll(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1 || lw < 0 || lh < 0 || lw > 1 << 30 || lh > 1 << 30) return false;
    w = static_cast<int>(lw);
    h = static_cast<int>(lh);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// The packing fractions the sweep records, on its grid (StepUnit::PackingFraction),
// as Experiment does: nu_start + k step for k = 0, 1, ... up to the last at or
// below nu_end.
std::vector<double> grid_of(const ProtocolSettings& p) {
  std::vector<double> nu;
  for (long long k = 0;; ++k) {  // Experiment::at_end: the last grid point at or below nu_end
    const double v = p.nu_start + static_cast<double>(k) * p.step;
    if ((k > 0 && v > p.nu_end + 1e-6 * p.step) || k > 1000000) break;
    nu.push_back(v);
  }
  return nu;
}

// Each --at-nu target must be a moment the sweep reaches: say so before running.
void check_targets(const Settings& s, const std::vector<double>& targets) {
  const ProtocolSettings& p = s.protocol;
  for (double t : targets) {
    if (!(t > 0.0 && t < 1.0))
      throw UsageError(fmt::format("--at-nu {:.4g}: must be a packing fraction in (0, 1), e.g. --at-nu 0.84", t));
    if (p.step_unit != StepUnit::PackingFraction) {
      if (t >= p.nu_start - 1e-9 && t <= p.nu_end + 1e-9) continue;
      throw UsageError(fmt::format(
          "--at-nu {:.4g} is a moment that never comes: this sweep (wall steps of {:g}) records relaxed states "
          "from nu = {:g} to nu = {:g} (protocol.nu_start, protocol.nu_end). Choose nu in that range or change the "
          "sweep with --set protocol.nu_start=... / protocol.nu_end=...",
          t, p.step, p.nu_start, p.nu_end));
    }
    const std::vector<double> grid = grid_of(p);
    double best = 1e300;
    for (double g : grid) best = std::min(best, std::abs(g - t));
    if (best <= 0.5 * p.step * (1 + 1e-9)) continue;
    if (t < grid.front())
      throw UsageError(fmt::format(
          "--at-nu {:.4g} is a moment that never comes: this sweep records relaxed states from nu = {:.4g} to "
          "{:.4g} (protocol.nu_start = {:g}, nu_end = {:g}, step = {:g}). Choose nu in that range, or start the "
          "sweep lower, e.g. --set protocol.nu_start={:.4g}",
          t, grid.front(), grid.back(), p.nu_start, p.nu_end, p.step, t));
    throw UsageError(fmt::format(
        "--at-nu {:.4g} is a moment that never comes: this sweep records relaxed states at nu = {:.4g}, {:.4g}, ... "
        "{:.4g} (protocol.nu_start = {:g}, nu_end = {:g}, step = {:g}). Choose nu in that range, or widen the "
        "sweep, e.g. --set protocol.nu_end={:.4g}",
        t, grid.front(), grid.size() > 1 ? grid[1] : grid.front(), grid.back(), p.nu_start, p.nu_end, p.step,
        t > grid.back() ? t : p.nu_end));
  }
}

std::string nu_name(double nu) { return fmt::format("nu_{:.3f}.png", nu); }

class Job {
 public:
  explicit Job(const RenderArgs& a) : args_(a) {}
  int run();

 private:
  // `note`: the line under the status (the state's rest certificate).
  void frame(const Snapshot& snap, const std::string& file, const std::string& note);
  int make_mp4();

  const RenderArgs& args_;
  Settings settings_;
  fs::path out_;
  std::unique_ptr<render::Headless> headless_;
  render::RenderOptions options_;
  std::vector<std::string> frames_;
};

void Job::frame(const Snapshot& snap, const std::string& file, const std::string& note) {
  render::RenderOptions o = options_;
  o.note = note;
  const render::Image img = headless_->render(snap, o);
  const fs::path path = out_ / file;
  render::write_png(path.string(), img);
  frames_.push_back(file);
  std::printf("%s  (nu = %.4f, Z = %.3f, step %lld)\n", path.c_str(), snap.nu, snap.z, snap.step);
  std::fflush(stdout);
}

int Job::run() {
  // Everything that can be checked is checked before the (long) run.
  int width = 0, height = 0;
  if (!parse_size(args_.size, width, height))
    throw UsageError("--size " + args_.size + ": give WIDTHxHEIGHT in pixels, e.g. --size 1920x1080");
  if (width <= 0 || height <= 0)
    throw UsageError("--size " + args_.size + ": a picture needs at least 1 pixel on each side, e.g. --size 1920x1080");
  try {
    options_.force_scale = render::ForceScale::parse(args_.force_scale);
    render::colormap(args_.colormap);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  options_.colormap = args_.colormap;
  const std::map<std::string, ColorBy> color_by = {
      {"none", ColorBy::None},         {"contacts", ColorBy::Contacts},
      {"rattlers", ColorBy::Rattlers}, {"force", ColorBy::Force},
      {"photoelastic", ColorBy::Photoelastic}};
  options_.color_by = color_by.at(args_.color_by);

  settings_ = resolve_scene(args_.scene, args_.sets, std::nullopt);
  options_.title = settings_.name;
  std::vector<double> targets = args_.at_nu;
  std::sort(targets.begin(), targets.end());
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  check_targets(settings_, targets);

  out_ = args_.out;
  {
    std::vector<FileRole> files = scene_inputs(args_.scene, settings_);
    files.push_back({"--out's frame list", (out_ / "frames.ffconcat").string(), true});
    if (args_.mp4) files.push_back({"--out's MP4", (out_ / (settings_.name + ".mp4")).string(), true});
    if (args_.mp4 && settings_.name.find('/') != std::string::npos)
      throw Error(ErrorKind::Scene, "name = '" + settings_.name + "' holds a '/': the MP4 is named after the scene "
                                    "and would go outside --out " + args_.out + "; rename the scene");
    if (const std::string why = same_file_problem(files); !why.empty()) {
      print_error(why);
      return kExitUsage;  // as every subcommand says it
    }
  }
  {
    std::error_code ec;
    fs::create_directories(out_, ec);
    if (ec || !fs::is_directory(out_))
      throw Error(ErrorKind::Output, "--out " + args_.out + ": cannot make that folder (" +
                                         (ec ? ec.message() : std::string("a file is in the way")) +
                                         "); choose a folder you may write to");
    const fs::path probe = out_ / ".granular-render-probe";
    std::ofstream f(probe);
    if (!f) throw Error(ErrorKind::Output, "--out " + args_.out + ": cannot write there; choose a folder you may write to");
    f.close();
    fs::remove(probe, ec);
  }
  std::string ffmpeg;
  if (args_.mp4) {
    ffmpeg = render::find_on_path("ffmpeg");
    if (ffmpeg.empty())
      std::fprintf(stderr,
                   "note: --mp4 needs ffmpeg, which is not on PATH (install it: apt-get install ffmpeg); the "
                   "PNGs will still be written\n");
  }

  headless_ = std::make_unique<render::Headless>(width, height);  // GL errors before the run, too

  Experiment exp(settings_);
  for (const auto& w : exp.warnings()) std::fprintf(stderr, "granular: warning: %s\n", w.c_str());
  SnapshotOptions snap_options;
  snap_options.rattlers = true;

  const bool at_nu = !targets.empty();
  const bool every_k = args_.every > 0;
  // --at-nu: the best relaxed state so far for each target, written once the sweep is past it.
  struct Pending {
    double nu;
    double tolerance = 0;
    std::optional<Snapshot> best;
    std::string note;
    bool written = false;
  };
  std::vector<Pending> pending;
  for (double t : targets) pending.push_back(Pending{t, 0, std::nullopt, "", false});
  auto tolerance_at = [&](const Snapshot& snap) {
    const ProtocolSettings& p = settings_.protocol;
    if (p.step_unit == StepUnit::PackingFraction) return 0.5 * p.step * (1 + 1e-9);
    const double h = snap.periodic_y ? snap.height : snap.y_top - snap.y_bottom - 2.0 * snap.wall_radius;
    return 0.5 * snap.nu * p.step / std::max(h, 1e-12);  // nu ~ 1/H
  };
  auto flush_pending = [&](double nu_now, bool at_end) {
    for (Pending& p : pending)
      if (!p.written && p.best && (at_end || nu_now > p.nu + p.tolerance)) {
        frame(*p.best, nu_name(p.nu), p.note);
        p.written = true;
        p.best.reset();
      }
  };

  constexpr long long kSlice = 4096;
  while (!exp.done()) {
    if (every_k) {
      const long long steps = exp.world().steps();
      exp.advance(args_.every - steps % args_.every);
      if (exp.world().steps() % args_.every == 0) {
        frame(make_snapshot(exp.world(), snap_options), fmt::format("step_{:09}.png", exp.world().steps()), "moving: a step of the sweep, not a state at rest");
      }
      continue;
    }
    exp.advance(kSlice, [&](const Measurement& row, const World& w) {
      Snapshot snap = make_snapshot(w, snap_options);
      if (at_nu) {
        for (Pending& p : pending) {
          if (p.written) continue;
          p.tolerance = tolerance_at(snap);
          const double d = std::abs(snap.nu - p.nu);
          if (d <= p.tolerance && (!p.best || d < std::abs(p.best->nu - p.nu))) p.best = snap, p.note = rest_summary(row);
        }
        flush_pending(snap.nu, false);
      } else {
        frame(snap, fmt::format("relaxed_{:04}_nu_{:.3f}.png", row.index, row.nu), rest_summary(row));
      }
    });
  }
  flush_pending(0, true);
  std::string missed;
  for (const Pending& p : pending)
    if (!p.written) {
      missed += fmt::format("{}{:.4g}", missed.empty() ? "" : ", ", p.nu);
    }
  if (!missed.empty())
    throw UsageError("the sweep ended without a relaxed state within half a step of nu = " + missed +
                     "; no picture of it was written");
  if (frames_.empty()) std::fprintf(stderr, "note: the sweep ended before any chosen moment; no pictures\n");
  if (args_.mp4) {
    if (ffmpeg.empty()) {
      print_error("no MP4: --mp4 needs ffmpeg on PATH (install it: apt-get install ffmpeg). The " +
                  std::to_string(frames_.size()) + " PNG pictures are still in " + out_.string());
      return kExitNoGraphics;
    }
    return make_mp4();
  }
  return 0;
}

int Job::make_mp4() {
  if (frames_.empty()) return 0;
  render::VideoJob job;
  job.ffmpeg = render::find_on_path("ffmpeg");
  job.folder = out_.string();
  job.frames = frames_;
  job.output = (out_ / (settings_.name + ".mp4")).string();
  // A list or an MP4 that cannot be written whole is an output error (exit 4),
  // and so is ffmpeg failing on it: there is no MP4.
  const int rc = render::encode_video(job);
  if (rc != 0) {
    print_error("ffmpeg failed (exit " + std::to_string(rc) + ") making " + job.output + "; the PNGs are still in " +
                out_.string());
    return static_cast<int>(ErrorKind::Output);
  }
  std::printf("%s\n", job.output.c_str());
  return 0;
}

}  // namespace

void register_render_command(CLI::App& app, Selected& selected) {
  auto args = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand(
      "render",
      "Run a scene's sweep without a display (OpenGL through OSMesa) and write PNG pictures of chosen moments.\n"
      "Exit codes: 2 bad scene or option, 3 unreadable input, 4 output not writable, 5/6 the run failed,\n"
      "7 no OSMesa / OpenGL 3.3 or no ffmpeg for --mp4.");
  sub->footer(
      "Pictures: DIR/relaxed_NNNN_nu_X.XXX.png (each relaxed state), DIR/step_NNNNNNNNN.png (--every K),\n"
      "DIR/nu_X.XXX.png (--at-nu). GRANULAR_OSMESA_LIBRARY names another libOSMesa than libOSMesa.so.8.");
  sub->add_option("scene", args->scene,
                  "Scene: a TOML file, or a preset's name when no such file exists (" + join(preset_names(), ", ") + ")")
      ->type_name("SCENE")
      ->required();
  sub->add_option("--out", args->out, "Folder for the pictures (made if missing)")->required();
  sub->add_option("--size", args->size, "Picture size WIDTHxHEIGHT in pixels")->capture_default_str();
  auto* relaxed = sub->add_flag("--every-relaxed", args->every_relaxed, "A picture of each relaxed state (the default)");
  auto* every = sub->add_option("--every", args->every, "A picture every K steps");
  auto* at = sub->add_option("--at-nu", args->at_nu,
                             "Pictures of the relaxed states nearest these packing fractions (within half a "
                             "protocol step), e.g. 0.80,0.84,0.88; files nu_0.840.png")
                 ->delimiter(',')
                 ->allow_extra_args(false);
  relaxed->excludes(every)->excludes(at);
  every->excludes(at)->check(
      [](const std::string& v) {
        long long k = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), k);
        return ec == std::errc() && end == v.data() + v.size() && k > 0
                   ? std::string()
                   : "'" + v + "' must be a whole number of steps >= 1, e.g. --every 1000";
      },
      "STEPS");
  sub->add_option("--colormap", args->colormap, "Colour map of the contact forces")
      ->check(CLI::IsMember(render::colormap_names()))
      ->capture_default_str();
  sub->add_option("--force-scale", args->force_scale,
                  "Force at the top of the colour map: auto (the largest force), pNN (a percentile), or a value")
      ->capture_default_str();
  sub->add_option("--color-by", args->color_by, "Grain colours (photoelastic: fringes from each grain's contact loads)")
      ->check(CLI::IsMember({"none", "contacts", "rattlers", "force", "photoelastic"}))
      ->capture_default_str();
  sub->add_option("--set", args->sets, "Override a scene key, e.g. --set protocol.nu_end=0.8 (repeatable)")
      ->allow_extra_args(false);
  sub->add_flag("--mp4", args->mp4, "Also assemble the pictures into DIR/<scene>.mp4 (needs ffmpeg)");
  add_threads_option(*sub, args->threads);
  sub->callback([&selected, args] {
    if (args->threads > 0) args->sets.push_back("engine.threads=" + std::to_string(args->threads));
    selected = [args] {
      return guarded([&] {
        try {
          Job job(*args);
          return job.run();
        } catch (const UsageError& e) {
          print_error(e.what());
          return kUsageExit;
        } catch (const render::SizeError& e) {
          print_error(e.what());
          return kUsageExit;
        } catch (const render::GraphicsError& e) {
          print_error(e.what());
          return kExitNoGraphics;
        }
      });
    };
  });
}

}  // namespace granular::app
