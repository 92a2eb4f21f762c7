#include "granular/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>

#include "granular/error.hpp"
#include "input_file.hpp"

namespace granular {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBuffer = 1 << 20;

// The file a write to `path` replaces: a symbolic link's target (followed to the
// end), else the path itself.
std::string resolve_target(const std::string& path) {
  struct stat l {};
  if (::lstat(path.c_str(), &l) != 0 || !S_ISLNK(l.st_mode)) return path;
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(path, ec);
  return ec ? path : real.string();
}

fs::path folder_of(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

// "" or why the existing target may not be replaced.
std::string target_problem(const std::string& path, const std::string& target) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  const std::string shown = target == path ? "'" + path + "'" : "'" + path + "' (which leads to '" + target + "')";
  if (S_ISDIR(st.st_mode)) return shown + " is a folder";
  return shown + " is " + file_kind(st.st_mode) +
         ", not a regular file: granular writes a file whole by renaming a new one over it, which would put a "
         "regular file in its place; give the path of a regular file";
}

void sync_folder(const fs::path& dir) {
  // The rename is durable once the folder is; some file systems cannot fsync a
  // folder (EINVAL), and by now the file is whole under its name either way.
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d < 0) return;
  (void)::fsync(d);
  ::close(d);
}

std::string random_suffix() {
  static std::atomic<unsigned> counter{0};
  static const char digits[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::minstd_rand r(static_cast<unsigned>(::getpid()) * 2654435761u ^
                     static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                     counter.fetch_add(1) * 40503u);
  std::string s(6, 'x');
  for (char& c : s) c = digits[r() % 36];
  return s;
}

// NAME.XXXXXX.tmp beside the target (a name too long for that: .granular.XXXXXX.tmp).
std::string temporary_name(const std::string& target) {
  const fs::path p(target);
  if (p.filename().string().size() > 240) return (folder_of(target) / (".granular." + random_suffix() + ".tmp")).string();
  return target + "." + random_suffix() + ".tmp";
}

std::string message(const std::string& what, const std::string& path, const std::string& why, const std::string& fix) {
  return "cannot write " + (what.empty() ? "" : what + " ") + "'" + path + "': " + why + (fix.empty() ? "" : "; " + fix) +
         ".";
}

// Renames `temp` (whole, fsync'd) over `target`; "" or why not.
std::string rename_over(const std::string& temp, const std::string& path, const std::string& target, Fsync fsync) {
  // Checked again just before: the target may have changed since the temporary was made.
  if (std::string why = target_problem(path, target); !why.empty()) return why;
  if (::rename(temp.c_str(), target.c_str()) != 0)
    return "cannot rename '" + temp + "' over it: " + std::strerror(errno);
  if (fsync == Fsync::Yes) sync_folder(folder_of(target));
  return "";
}

}  // namespace

std::string atomic_write_problem(const std::string& path) {
  if (path.empty()) return "the path is empty";
  const std::string target = resolve_target(path);
  if (std::string why = target_problem(path, target); !why.empty()) return why;
  const std::string dir = folder_of(target).string();
  const std::string folder = "the folder '" + dir + "'";
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0) return folder + " does not exist";
  if (!S_ISDIR(ds.st_mode)) return "'" + dir + "' is not a folder";
  if (::access(dir.c_str(), W_OK | X_OK) != 0) return folder + " is not writable (" + std::strerror(errno) + ")";
  return "";
}

AtomicFile::AtomicFile(std::string path, std::string fix, std::string what, Fsync fsync)
    : path_(std::move(path)), fix_(std::move(fix)), what_(std::move(what)), fsync_(fsync) {
  target_ = resolve_target(path_);
  if (std::string why = target_problem(path_, target_); !why.empty())
    throw Error(ErrorKind::Output, message(what_, path_, why, fix_));
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_ = temporary_name(target_);
    // O_EXCL: never over another writer's temporary, nor through a link planted there.
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0 || errno != EEXIST) break;
  }
  if (fd_ < 0) {
    const int err = errno;
    temp_.clear();
    throw Error(ErrorKind::Output, message(what_, path_, std::strerror(err), fix_));
  }
  buffer_.reserve(kBuffer);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::fail(const std::string& why) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  throw Error(ErrorKind::Output, message(what_, path_, why, fix_));
}

void AtomicFile::drain() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(n < 0 ? std::strerror(errno) : std::strerror(ENOSPC));
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) fail("the file was already closed");
  if (buffer_.size() + bytes.size() > kBuffer) drain();
  if (bytes.size() >= kBuffer) {
    buffer_.assign(bytes);  // one large piece: written at once
    drain();
  } else {
    buffer_.append(bytes);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) fail("the file was already closed");
  drain();
  // A full disk or an I/O error may first show here (delayed allocation, NFS).
  if (fsync_ == Fsync::Yes && ::fsync(fd_) != 0) fail(std::strerror(errno));
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(std::strerror(errno));
  if (std::string why = rename_over(temp_, path_, target_, fsync_); !why.empty()) fail(why);
  committed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view content, const std::string& fix,
                           const std::string& what, Fsync fsync) {
  AtomicFile f(path, fix, what, fsync);
  f.write(content);
  f.commit();
}

std::string temporary_path_beside(const std::string& path) {
  return temporary_name(resolve_target(path));
}

void replace_with(const std::string& written, const std::string& path, const std::string& fix,
                  const std::string& what) {
  const std::string target = resolve_target(path);
  std::string why;
  const int fd = ::open(written.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    why = std::strerror(errno);
  } else {
    if (::fsync(fd) != 0) why = std::strerror(errno);
    ::close(fd);
  }
  if (why.empty()) why = rename_over(written, path, target, Fsync::Yes);
  if (!why.empty()) {
    ::unlink(written.c_str());
    throw Error(ErrorKind::Output, message(what, path, why, fix));
  }
}

}  // namespace granular
