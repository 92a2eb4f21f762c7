#include "progress.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "granular/experiment.hpp"

namespace granular::app {

std::string progress_bar(double fraction, int width) {
  const int filled = static_cast<int>(fraction * width + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  return bar;
}

StatusLine::StatusLine() : tty_(isatty(STDERR_FILENO) == 1), last_draw_(std::chrono::steady_clock::now()) {}

bool StatusLine::due(std::chrono::milliseconds interval, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < interval) return false;
  last_draw_ = now;
  return true;
}

void StatusLine::draw(const std::string& text) {
  std::fprintf(stderr, "\r%s\033[K", text.c_str());
  std::fflush(stderr);
  open_ = true;
}

void StatusLine::clear() {
  if (open_) std::fputs("\r\033[K", stderr);
  open_ = false;
}

void StatusLine::end() {
  if (open_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  open_ = false;
}

Progress::Progress(bool enabled, const Experiment& e)
    : enabled_(enabled),
      nu_start_(e.settings().protocol.nu_start),
      nu_end_(e.settings().protocol.nu_end),
      first_step_(e.world().steps()),
      t0_(std::chrono::steady_clock::now()) {}

double Progress::steps_per_second(long long steps) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  return s > 0 ? static_cast<double>(steps - first_step_) / s : 0.0;
}

void Progress::update(const Experiment& e, long long rows_written, double z, double relaxed_nu, bool recorded) {
  if (!enabled_) return;
  const double nu = e.nu();
  const long long steps = e.world().steps();
  const bool relaxed = !std::isnan(relaxed_nu);
  const std::string zs = z >= 0 ? fmt::format("{:.3f}", z) : "-";
  const char* zbuf = zs.c_str();
  if (!line_.tty()) {
    if (relaxed && recorded) {
      std::fprintf(stderr, "granular: relaxed  nu = %.4f  Z = %s  rows = %lld  steps = %lld  %.3g steps/s\n",
                   relaxed_nu, zbuf, rows_written, steps, steps_per_second(steps));
    } else if (relaxed && !approach_said_) {
      std::fprintf(stderr, "granular: approach to nu_start = %.4f under way (now at nu = %.4f; its relaxed states are not recorded)\n",
                   nu_start_, relaxed_nu);
      approach_said_ = true;
    } else {
      return;
    }
    std::fflush(stderr);
    return;
  }
  // Redraw at every recorded state, otherwise at most ten times a second.
  if (!line_.due(std::chrono::milliseconds(100), relaxed && recorded)) return;
  const double span = nu_end_ - nu_start_;
  const double f = span > 0 ? std::clamp((nu - nu_start_) / span, 0.0, 1.0) : 1.0;
  char text[512];
  std::snprintf(text, sizeof text, "[%s] nu %.4f (%.2f-%.2f)  Z %s  rows %lld  %.3g steps/s",
                progress_bar(f, 30).c_str(), nu, nu_start_, nu_end_, zbuf, rows_written, steps_per_second(steps));
  line_.draw(text);
}

void Progress::finish() {
  if (enabled_) line_.end();
}

}  // namespace granular::app
