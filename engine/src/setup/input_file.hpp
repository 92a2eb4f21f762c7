// Reading an input file (a scene, a configuration, a checkpoint): only a regular
// file, never blocking, every read error an error.
//
// A character device or a FIFO as an input never ends (/dev/zero: memory grew
// until bad_alloc) or never starts (a FIFO nobody writes blocks the open, and
// Ctrl-C then met an unreadable file); both are refused, naming what the path is.
// The open does not block (O_NONBLOCK) and what it opened is checked (fstat),
// so a FIFO is refused at once. A read that fails (EIO: /proc/self/mem) is an
// input error, not the end of an empty file.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>

namespace granular {

// Messages read "cannot read WHAT 'PATH': WHY" followed by `fix` as given (for
// instance " (check the path)"). Throw Error(Input).

// What a path that is not a regular file is ("a folder", "a FIFO (named pipe)", ...),
// for the messages of readers and writers alike.
const char* file_kind(mode_t m);

// An open descriptor of the regular file `path` (the caller closes it).
int open_input_file(const std::string& path, const std::string& what, const std::string& fix);

// The whole file, refused past `max_bytes` with its size and the limit.
std::string read_input_file(const std::string& path, const std::string& what, const std::string& fix,
                            std::uint64_t max_bytes);

// Throws unless `path` is a regular file that opens (for readers that stream).
void check_input_file(const std::string& path, const std::string& what, const std::string& fix);

}  // namespace granular
