#include "engine/core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "engine/core/error.h"

namespace hapticd {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The size of a regular file of at most max_bytes, from stat data; throws otherwise.
std::uint64_t checked_size(const struct stat& st, const std::string& path, const char* what, std::uint64_t max_bytes) {
  if (!S_ISREG(st.st_mode)) {
    throw InputError(SourceLocation{path, 0, 0},
                     std::string(what) + " is " + kind_of(st.st_mode) + ", not a regular file");
  }
  // /proc and /sys files report size 0 (or 4096) whatever they hold: refuse them, they are not inputs.
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    throw InputError(SourceLocation{path, 0, 0}, std::string(what) + " is " + describe_bytes(size) +
                                                     ", over the limit of " + describe_bytes(max_bytes));
  }
  return size;
}

[[noreturn]] void throw_errno(const std::string& path, const char* what, int err) {
  throw InputError(SourceLocation{path, 0, 0}, std::string("cannot open ") + what + ": " + std::strerror(err));
}

}  // namespace

std::string describe_bytes(std::uint64_t bytes) {
  char buf[48];
  if (bytes < 1024) {
    std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  } else if (bytes < kMiB) {
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(bytes) / 1024.0);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / static_cast<double>(kMiB));
  }
  return buf;
}

std::uint64_t check_input_file(const std::string& path, const char* what, std::uint64_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw_errno(path, what, errno);
  return checked_size(st, path, what, max_bytes);
}

std::string read_input_file(const std::string& path, const char* what, std::uint64_t max_bytes) {
  check_input_file(path, what, max_bytes);
  // O_NONBLOCK: if the path became a FIFO since the check, open does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) throw_errno(path, what, errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw_errno(path, what, errno);
  const std::uint64_t size = checked_size(st, path, what, max_bytes);

  std::string text;
  text.resize(static_cast<std::size_t>(size));
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      // The file may be longer than stat said (it grows): read on, in bounded steps, up to the cap.
      if (text.size() >= max_bytes) {
        char probe = 0;
        const ssize_t n = ::read(fd, &probe, 1);
        if (n > 0) {
          throw InputError(SourceLocation{path, 0, 0},
                           std::string(what) + " grew past the limit of " + describe_bytes(max_bytes) + " while read");
        }
        break;
      }
      const std::uint64_t grown = std::min<std::uint64_t>(max_bytes, text.size() + 64 * 1024);
      text.resize(static_cast<std::size_t>(grown));
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(SourceLocation{path, 0, 0}, std::string("cannot read ") + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace hapticd
