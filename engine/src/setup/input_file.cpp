#include "input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "granular/error.hpp"

namespace granular {

const char* file_kind(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

namespace {

[[noreturn]] void refuse(const std::string& what, const std::string& path, const std::string& why,
                         const std::string& fix) {
  throw Error(ErrorKind::Input, "cannot read " + what + " '" + path + "': " + why + fix);
}

}  // namespace

int open_input_file(const std::string& path, const std::string& what, const std::string& fix) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) refuse(what, path, std::strerror(errno), fix);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    refuse(what, path, std::strerror(err), fix);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    refuse(what, path,
           std::string("it is ") + file_kind(st.st_mode) +
               ", not a regular file (a device or a FIFO may never end, or never begin); give the path of a file",
           "");
  }
  // Blocking reads from here on: a regular file's never wait long.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

std::string read_input_file(const std::string& path, const std::string& what, const std::string& fix,
                            std::uint64_t max_bytes) {
  const int fd = open_input_file(path, what, fix);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      refuse(what, path, std::string("read error: ") + std::strerror(err), " (check the file and the disk)");
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      refuse(what, path,
             "it is larger than " + std::to_string(max_bytes) + " bytes, more than any such file holds; give the "
             "path of the right file",
             "");
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

void check_input_file(const std::string& path, const std::string& what, const std::string& fix) {
  ::close(open_input_file(path, what, fix));
}

}  // namespace granular
