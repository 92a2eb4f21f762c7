#include "granular/trajectory.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include "granular/atomic_file.hpp"
#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "trajectory_formats.hpp"

namespace granular {
namespace {

namespace fs = std::filesystem;

const std::regex& trajectory_name() {
  static const std::regex r(R"(^(frame_([0-9]+)\.(xyz|vtp)|contacts_([0-9]+)\.dump|trajectory\.pvd)$)");
  return r;
}

// The step in a frame's or network's name, -1 for the index.
long long step_of(const std::string& name) {
  std::smatch m;
  if (!std::regex_match(name, m, trajectory_name())) return -1;
  const std::string digits = m[2].matched ? m[2].str() : m[4].str();
  if (digits.empty()) return -1;
  try {
    return std::stoll(digits);
  } catch (...) {
    return -1;
  }
}

std::string padded(long long step) { return fmt::format("{:010d}", step); }

const char* kFix = "free some disk space or choose another folder with --trajectory DIR";

}  // namespace

std::vector<std::string> trajectory_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (std::regex_match(name, trajectory_name())) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> save_frame_files(const TrajectoryFrame& frame, const std::string& base) {
  const std::string fix = "choose a folder you may write to (GRANULAR_OUTPUT_DIR)";
  std::vector<std::string> paths;
  std::string text;
  append_extxyz(text, frame);
  write_file_atomically(base + ".xyz", text, fix);
  paths.push_back(base + ".xyz");
  text.clear();
  append_vtp(text, frame);
  write_file_atomically(base + ".vtp", text, fix);
  paths.push_back(base + ".vtp");
  text.clear();
  append_dump_local(text, frame);
  write_file_atomically(base + ".dump", text, fix);
  paths.push_back(base + ".dump");
  write_configuration(base + ".csv", frame.state);
  paths.push_back(base + ".csv");
  return paths;
}

TrajectoryWriter::TrajectoryWriter(const std::string& dir, TrajectoryFormat format, long long resume_step)
    : dir_(dir), format_(format) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(ErrorKind::Output, "the trajectory folder '" + dir +
                                       "' is a file: give a folder (it is made if missing) with --trajectory DIR");
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir) || ::access(dir.c_str(), W_OK) != 0)
    throw Error(ErrorKind::Output, "cannot write the trajectory folder '" + dir + "': " +
                                       (ec ? ec.message() : std::string(std::strerror(EACCES))) +
                                       "; fix its permissions or choose another folder with --trajectory DIR");
  const std::vector<std::string> files = trajectory_files(dir);
  if (resume_step < 0) {
    if (!files.empty())
      throw Error(ErrorKind::Output,
                  fmt::format("the trajectory folder '{}' already holds {} file{} of an earlier trajectory ({}{}): "
                              "nothing was overwritten; choose another folder with --trajectory DIR, or remove them",
                              dir, files.size(), files.size() == 1 ? "" : "s", files.front(),
                              files.size() > 1 ? ", ..." : ""));
  } else {
    // Keep what the interrupted run wrote up to its checkpoint; later frames would
    // be written again.
    for (const std::string& name : files) {
      const long long step = step_of(name);
      if (step > resume_step) fs::remove(fs::path(dir) / name, ec);
      if (format_ == TrajectoryFormat::Vtk && step >= 0 && step <= resume_step && name.ends_with(".vtp")) {
        std::ifstream in(fs::path(dir) / name, std::ios::binary);
        std::string head(4096, '\0');
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        head.resize(static_cast<std::size_t>(in.gcount()));
        PvdEntry e;
        e.file = name;
        if (vtp_time_value(head, e.time)) pvd_.push_back(e);
      }
    }
  }
  thread_ = std::thread([this] { run(); });
}

TrajectoryWriter::~TrajectoryWriter() {
  {
    std::unique_lock lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TrajectoryWriter::throw_if_failed() {
  if (!error_.empty()) throw Error(ErrorKind::Output, error_);
}

void TrajectoryWriter::push(Job job) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < 2 || !error_.empty(); });
  throw_if_failed();
  queue_.push_back(std::move(job));
  changed_.notify_all();
}

void TrajectoryWriter::write_frame(TrajectoryFrame frame, bool with_network) {
  ++frames_;
  if (with_network) ++networks_;
  push({std::move(frame), true, with_network});
}

void TrajectoryWriter::write_network(TrajectoryFrame frame) {
  ++networks_;
  push({std::move(frame), false, true});
}

void TrajectoryWriter::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return (queue_.empty() && !busy_) || !error_.empty(); });
  throw_if_failed();
}

void TrajectoryWriter::run() {
  using clock = std::chrono::steady_clock;
  auto last_index = clock::now();
  bool index_stale = false;
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) break;  // stopping, nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    std::string failure;
    try {
      write_job(job);
      // The .pvd is only an index of the frames (rebuilt from them on resume):
      // rewritten at most once a second, and when the queue runs dry.
      if (format_ == TrajectoryFormat::Vtk && job.frame_file) index_stale = true;
      bool idle;
      {
        std::unique_lock lock(mutex_);
        idle = queue_.empty();
      }
      if (index_stale && (idle || clock::now() - last_index > std::chrono::seconds(1))) {
        write_file_atomically((fs::path(dir_) / "trajectory.pvd").string(), pvd_text(pvd_), kFix);
        last_index = clock::now();
        index_stale = false;
      }
    } catch (const std::exception& e) {
      failure = e.what();
    }
    {
      std::unique_lock lock(mutex_);
      busy_ = false;
      if (!failure.empty() && error_.empty()) error_ = failure;
    }
    changed_.notify_all();
  }
}

void TrajectoryWriter::write_job(Job& job) {
  complete_frame(job.frame);  // the contact search, here rather than on the engine's thread
  const TrajectoryFrame& f = job.frame;
  std::string text;
  if (job.frame_file) {
    const bool vtk = format_ == TrajectoryFormat::Vtk;
    const std::string name = "frame_" + padded(f.step) + (vtk ? ".vtp" : ".xyz");
    if (vtk) append_vtp(text, f);
    else append_extxyz(text, f);
    write_file_atomically((fs::path(dir_) / name).string(), text, kFix);
    if (vtk) {
      // A frame written again (the same step) replaces its entry.
      pvd_.erase(std::remove_if(pvd_.begin(), pvd_.end(), [&](const PvdEntry& e) { return e.file == name; }),
                 pvd_.end());
      pvd_.push_back({f.time, name});
    }
  }
  if (job.network_file) {
    text.clear();
    append_dump_local(text, f);
    write_file_atomically((fs::path(dir_) / ("contacts_" + padded(f.step) + ".dump")).string(), text, kFix);
  }
}

}  // namespace granular
