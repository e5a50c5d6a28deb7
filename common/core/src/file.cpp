#include "teleop/core/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "teleop/core/error.hpp"
#include "teleop/core/shutdown.hpp"

namespace teleop {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& step, int err) {
  throw Error(path + ": cannot write the file: " + step + ": " + std::strerror(err));
}

/// The folder that holds `path` ("." for a bare name).
std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

void sync_folder(int fd, const std::string& path, const std::string& folder) {
  while (::fsync(fd) != 0) {
    if (errno == EINTR) continue;
    // A file system that cannot sync a folder (EINVAL) has nothing more to make durable.
    if (errno == EINVAL) return;
    const int err = errno;
    ::close(fd);
    fail(path, "fsync of the folder " + folder, err);
  }
}

/// rename() `tmp` over `path`, then fsync() the folder so that the rename is durable.
void rename_and_sync(const std::string& tmp, const std::string& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "rename from " + tmp, err);
  }
  const std::string folder = folder_of(path);
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) fail(path, "open of the folder " + folder, errno);
  sync_folder(dir, path, folder);
  ::close(dir);
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view contents) {
  const ShutdownDeferral defer;
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "create " + tmp, errno);
  const auto give_up = [&](const std::string& step, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, step, err);
  };
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      give_up("write to " + tmp, errno);
    }
    done += static_cast<std::size_t>(n);
  }
  while (::fsync(fd) != 0) {
    if (errno != EINTR) give_up("fsync of " + tmp, errno);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "close of " + tmp, err);
  }
  rename_and_sync(tmp, path);
}

void replace_file_atomic(const std::string& tmp, const std::string& path) {
  const ShutdownDeferral defer;
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "open of " + tmp, err);
  }
  while (::fsync(fd) != 0) {
    if (errno == EINTR) continue;
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, "fsync of " + tmp, err);
  }
  ::close(fd);
  rename_and_sync(tmp, path);
}

std::string open_failure(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  return "it opens now";
}

}  // namespace teleop
