#include "render/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace granular::render {

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  const std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    std::error_code ec;
    if (::access(candidate.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(candidate, ec)) return candidate;
    start = end + 1;
  }
  return {};
}

namespace {

// The exit status of a child, or -1 when it did not exit normally.
int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<char*> c_argv(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

}  // namespace

int run_program(const std::vector<std::string>& args) {
  if (args.empty()) return -1;
  std::vector<char*> argv = c_argv(args);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  return wait_for(pid);
}

PipeProcess::PipeProcess(const std::vector<std::string>& args) {
  if (args.empty()) throw std::runtime_error("no program to run");
  std::vector<char*> argv = c_argv(args);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start ") + args[0] + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    ::dup2(fds[0], 0);  // dup2 leaves fd 0 open across exec
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  ::close(fds[0]);
  fd_ = fds[1];
  pid_ = pid;
}

PipeProcess::~PipeProcess() { finish(); }

bool PipeProcess::write(const void* data, std::size_t size) {
  if (fd_ < 0) return false;
  // A program that has exited raises SIGPIPE in the writing thread; the write
  // should fail instead, so that thread blocks it for good (its pending
  // SIGPIPE is never delivered).
  sigset_t pipe_only;
  sigemptyset(&pipe_only);
  sigaddset(&pipe_only, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_only, nullptr);
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= static_cast<std::size_t>(n);
  }
  return true;
}

int PipeProcess::finish() {
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
  if (pid_ > 0) status_ = wait_for(pid_), pid_ = -1;
  return status_;
}

}  // namespace granular::render
