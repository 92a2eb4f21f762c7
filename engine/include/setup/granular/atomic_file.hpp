// The one way the program writes a file: whole or absent.
//
// The bytes go to a new file beside the target (NAME.XXXXXX.tmp, in the same
// folder, so the rename stays on one file system), which is fsync'd and renamed
// over the target; then the folder is fsync'd, so that after a crash or a power
// cut the name holds the earlier file or the new one, whole. Any failure (a full
// disk, a failed rename) removes the temporary and leaves an earlier file as it
// was. A process killed mid-write leaves at most a NAME.XXXXXX.tmp beside it.
//
// Only a regular file, or nothing, is replaced. A target that exists and is
// something else (a character device such as /dev/null, a FIFO, a socket, a
// folder) is refused with Error(Output) naming it: a rename would put a regular
// file in the device's place (as root, over the system's /dev/null), and writing
// into it could not be whole (a FIFO's reader takes half a file from a writer that
// dies) and may block for ever (a FIFO nobody reads). A symbolic link is followed:
// the file it names is replaced and the link stays.
#pragma once

#include <string>
#include <string_view>

namespace granular {

// Whether the bytes are fsync'd before the rename (and the folder after it).
// Without, a file stays whole against a crash of the program but not of the
// machine: for what is rewritten many times a second and read at once (the GUI's
// state file for its tests), where an fsync per frame would cost frames.
enum class Fsync { Yes, No };

// Why `path` cannot be written by AtomicFile ("'/dev/null' is a character device,
// not a regular file: ..."), or "" when it can as far as can be told beforehand:
// nothing or a regular file there, in a folder that exists and may be written.
// The checks a command makes before a long run.
std::string atomic_write_problem(const std::string& path);

class AtomicFile {
 public:
  // Checks the target and creates the temporary. Messages read "cannot write
  // [WHAT ]'PATH': WHY; FIX." (WHAT: "configuration file", "" for none).
  // Throws Error(Output).
  AtomicFile(std::string path, std::string fix, std::string what = "", Fsync fsync = Fsync::Yes);
  ~AtomicFile();  // not committed: the temporary is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);  // buffered; throws Error(Output)
  // Flushes, fsyncs, renames over the target and fsyncs the folder. Throws
  // Error(Output); the target is then as it was.
  void commit();

  const std::string& path() const { return path_; }      // as given
  const std::string& target() const { return target_; }  // the file replaced (links followed)

 private:
  [[noreturn]] void fail(const std::string& why);
  void drain();
  std::string path_, target_, fix_, what_, temp_;
  std::string buffer_;
  int fd_ = -1;
  Fsync fsync_ = Fsync::Yes;
  bool committed_ = false;
};

// The whole of `content` as `path` (AtomicFile). Throws Error(Output).
void write_file_atomically(const std::string& path, std::string_view content, const std::string& fix,
                           const std::string& what = "", Fsync fsync = Fsync::Yes);

// For a file another program writes (ffmpeg's MP4): a fresh name beside `path`
// for it to write to, and the step that fsyncs it and renames it over `path`
// (removing it on failure) as AtomicFile::commit does. Throws Error(Output).
std::string temporary_path_beside(const std::string& path);
void replace_with(const std::string& written, const std::string& path, const std::string& fix,
                  const std::string& what = "");

}  // namespace granular
