#include "ensemble_progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace granular::app {

namespace {
bool same(const EnsembleMember& a, const EnsembleMember& b) { return a.seed == b.seed && a.grains == b.grains; }
}  // namespace

EnsembleProgress::EnsembleProgress(bool enabled, std::size_t members, const std::vector<MemberResult>& done,
                                   const std::vector<EnsembleMember>& todo, int jobs)
    : enabled_(enabled),
      members_(members),
      done_(done.size()),
      jobs_(std::max(1, jobs)),
      todo_(todo),
      t0_(std::chrono::steady_clock::now()) {
  for (const MemberResult& r : done) {
    auto& [total, count] = seconds_by_size_[r.grains];
    total += r.seconds, ++count;
  }
}

std::string EnsembleProgress::duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) return fmt::format("{:.0f} s", s);
  if (s < 3600) return fmt::format("{} min {:02d} s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return fmt::format("{} h {:02d} min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
}

double EnsembleProgress::seconds_left_locked() const {
  // The work left at each size's mean member time, less what the running ones have done, over the jobs.
  const auto now = std::chrono::steady_clock::now();
  double work = 0;
  for (const EnsembleMember& m : todo_) {
    const auto it = seconds_by_size_.find(m.grains);
    if (it == seconds_by_size_.end()) return NAN;
    const double mean = it->second.first / it->second.second;
    double spent = 0;
    if (const auto s = started_at_.find({m.seed, m.grains}); s != started_at_.end())
      spent = std::chrono::duration<double>(now - s->second).count();
    work += std::max(0.0, mean - spent);
  }
  return work / jobs_;
}

void EnsembleProgress::started(const EnsembleMember& m) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  running_.push_back(m);
  started_at_[{m.seed, m.grains}] = std::chrono::steady_clock::now();
  draw_locked(true);
}

void EnsembleProgress::stopped(const EnsembleMember& m) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(running_, [&](const EnsembleMember& x) { return same(x, m); });
}

void EnsembleProgress::finished(const MemberResult& r) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  std::erase_if(running_, [&](const EnsembleMember& x) { return same(x, r.member); });
  std::erase_if(todo_, [&](const EnsembleMember& x) { return same(x, r.member); });
  started_at_.erase({r.member.seed, r.member.grains});
  auto& [total, count] = seconds_by_size_[r.grains];
  total += r.seconds, ++count;
  line_.clear();
  std::fprintf(stderr, "granular: ensemble: %zu/%zu done: seed %llu, N %d: nu_J = %.5f, Z_c = %.3f, beta = %.3g, "
               "psi = %.3g (%.1f s)\n",
               done_, members_, static_cast<unsigned long long>(r.member.seed), r.grains, r.nu_j, r.z_c,
               r.beta.exponent, r.psi.exponent, r.seconds);
  draw_locked(true);
}

void EnsembleProgress::tick() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  draw_locked(false);
}

void EnsembleProgress::draw_locked(bool force) {
  if (!line_.tty()) {
    std::fflush(stderr);
    return;
  }
  if (!line_.due(std::chrono::milliseconds(250), force)) return;
  const auto now = std::chrono::steady_clock::now();
  const double f = members_ ? static_cast<double>(done_) / static_cast<double>(members_) : 1.0;
  std::string running;
  for (const EnsembleMember& m : running_)
    running += fmt::format("{}seed {} N {}", running.empty() ? "" : ", ", m.seed, m.grains);
  const double elapsed = std::chrono::duration<double>(now - t0_).count();
  const double left = seconds_left_locked();
  const std::string eta = std::isnan(left) ? "" : ", about " + duration(left) + " left";
  line_.draw(fmt::format("[{}] {}/{} members  {}{}  {}{}", progress_bar(f, 24), done_, members_,
                         running.empty() ? "" : "running: ", running, duration(elapsed), eta));
}

void EnsembleProgress::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  line_.end();
  std::fflush(stderr);
}

}  // namespace granular::app
