#include "granular/live_mechanics.hpp"

#include <exception>

#include "granular/error.hpp"

namespace granular {

MechanicsWorker::MechanicsWorker(std::function<void()> done) : done_(std::move(done)) {
  thread_ = std::thread(&MechanicsWorker::loop, this);
}

MechanicsWorker::~MechanicsWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    waiting_.clear();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MechanicsWorker::submit(const MechanicsRequest& request, const World& world, const MechanicsOptions& options) {
  Job job{request, world.state(), world.box(), world.settings(), options};
  // One thread: the engine's pool is its own, and the worker shares the cores
  // with the engine and the drawing already.
  job.settings.threads = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_.push_back(std::move(job));
    if (waiting_.size() > kMechanicsBacklog) waiting_.pop_front();
  }
  wake_.notify_one();
}

void MechanicsWorker::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  waiting_.clear();
  results_.clear();
  latest_.reset();
  ++generation_;
}

std::vector<std::shared_ptr<const LiveMechanics>> MechanicsWorker::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<const LiveMechanics>> out;
  out.swap(results_);
  return out;
}

std::shared_ptr<const LiveMechanics> MechanicsWorker::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::size_t MechanicsWorker::backlog() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return waiting_.size() + (measuring_ ? 1 : 0);
}

void MechanicsWorker::loop() {
  for (;;) {
    Job job;
    long long generation = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || !waiting_.empty(); });
      if (stop_) return;
      job = std::move(waiting_.back());  // the newest first (live_mechanics.hpp)
      waiting_.pop_back();
      measuring_ = true;
      generation = generation_;
    }
    auto out = std::make_shared<LiveMechanics>();
    out->of = job.request;
    const double t0 = out->start_clock = steady_seconds();
    try {
      const World w(std::move(job.state), job.box, job.settings);
      // A backbone of a few grains has fewer non-trivial modes than the GUI
      // asks for (measure_mechanics refuses that): then as many as it has.
      for (MechanicsOptions o = job.options;;) {
        try {
          out->mechanics = measure_mechanics(w, o);
          break;
        } catch (const Error& e) {
          if (e.kind() != ErrorKind::Scene || o.modes <= 1) throw;
          o.modes = 1;
        }
      }
      out->ok = true;
    } catch (const std::exception& e) {
      out->error = e.what();
    }
    out->done_clock = steady_seconds();
    out->seconds = out->done_clock - t0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      measuring_ = false;
      if (generation == generation_) {
        if (!latest_ || out->of.serial > latest_->of.serial) latest_ = out;
        results_.push_back(std::move(out));
      }
    }
    if (done_) done_();
  }
}

}  // namespace granular
