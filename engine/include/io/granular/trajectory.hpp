// Trajectories on disk (README, Trajectories): frames in one folder, one file per
// frame, each written whole or not at all.
//
//   DIR/frame_<step>.xyz     extended XYZ frames          (format extxyz)
//   DIR/frame_<step>.vtp     VTK PolyData frames          (format vtk)
//   DIR/trajectory.pvd       ParaView's index of the .vtp frames, in time order
//   DIR/contacts_<step>.dump the force network of each recorded state, LAMMPS
//                            dump local (both formats)
// <step> is the MD step, zero-padded to ten digits so that names sort in time.
//
// Design note. Formatting a frame of 10^5 grains takes longer than a hundred MD
// steps of it; the engine only copies the state (make_trajectory_frame) and a
// writer thread formats and writes, while the run steps on. At most two frames
// wait; a third write waits for the writer (memory stays bounded). Each file is
// written whole or not at all (atomic_file.hpp), so a crash or a full disk never
// leaves half a frame. An error of the writer (a full disk) is thrown by the next write() or by
// finish(), naming the file. A run resumed at step S keeps the frames up to S and
// removes any later ones (left by a run that went on past its checkpoint), so the
// trajectory continues without a gap or a duplicate.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "granular/trajectory_format.hpp"
#include "granular/trajectory_frame.hpp"

namespace granular {

struct PvdEntry;  // trajectory_formats.hpp, private to the io layer: the writers of each format

// The files of the trajectory in `dir` (frames and force networks), sorted.
std::vector<std::string> trajectory_files(const std::string& dir);

// One frame as BASE.xyz (extended XYZ), BASE.vtp (VTK), BASE.dump (its force
// network, dump local) and BASE.csv (the configuration, which
// grains.initial_configuration reads); returns the paths written. Throws
// Error(Output).
std::vector<std::string> save_frame_files(const TrajectoryFrame& frame, const std::string& base);

class TrajectoryWriter {
 public:
  // A fresh trajectory (resume_step < 0): DIR is made if missing and must hold no
  // trajectory yet. A resumed one continues the trajectory in DIR at resume_step.
  // Throws Error(Output) naming DIR and the fix.
  TrajectoryWriter(const std::string& dir, TrajectoryFormat format, long long resume_step = -1);
  ~TrajectoryWriter();  // waits for the writes in flight; their errors are dropped (call finish())
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  // Queues a frame (and, if asked, its force network as dump local): a captured
  // frame (capture_frame) is completed on the writer's thread.
  void write_frame(TrajectoryFrame frame, bool with_network);
  // Queues only the force network of a state.
  void write_network(TrajectoryFrame frame);
  // Waits until everything queued is on disk; throws the first write error.
  void finish();

  const std::string& dir() const { return dir_; }
  long long frames() const { return frames_; }      // frames queued by this writer
  long long networks() const { return networks_; }  // force networks queued

 private:
  struct Job {
    TrajectoryFrame frame;
    bool frame_file = false, network_file = false;
  };
  void push(Job job);
  void run();
  void write_job(Job& job);
  void throw_if_failed();

  std::string dir_;
  TrajectoryFormat format_;
  std::vector<PvdEntry> pvd_;  // writer thread only
  long long frames_ = 0, networks_ = 0;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  bool busy_ = false, stop_ = false;
  std::string error_;
  std::thread thread_;
};

}  // namespace granular
