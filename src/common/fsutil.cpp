#include "fsutil.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "errors.hpp"
#include "failpoint.hpp"

namespace gaitevo {
namespace {
[[noreturn]] void io_fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(errno));
}

// Removes the temporary file and throws, keeping the errno of the failure.
[[noreturn]] void discard_and_fail(const std::string& what, const std::string& tmp) {
  const int e = errno;
  ::unlink(tmp.c_str());
  errno = e;
  io_fail(what, tmp);
}

// The temporary file's data; failpoint FILE.write (fail: EIO, short: half, then ENOSPC).
void write_all(int fd, const std::string& data, const std::string& tmp, std::string_view kind) {
  const FailAction fp = failpoint(kind, "write");
  const char* p = data.data();
  std::size_t left = fp == FailAction::Short ? data.size() / 2 : data.size();
  while (left > 0) {
    const ssize_t n = fp == FailAction::Fail ? (errno = EIO, -1) : ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      errno = e;
      discard_and_fail("cannot write", tmp);
    }
    p += n;
    left -= std::size_t(n);
  }
  if (fp == FailAction::Short) {
    ::close(fd);
    errno = ENOSPC;
    discard_and_fail("cannot write", tmp);
  }
  failpoint_after(fp);
}

// fsync and close of the temporary file; failpoint FILE.fsync.
void sync_and_close(int fd, const std::string& tmp, std::string_view kind) {
  const FailAction fp = failpoint(kind, "fsync");
  const bool synced = fp == FailAction::Fail ? (errno = EIO, false) : ::fsync(fd) == 0;
  const int e = errno;
  if (::close(fd) != 0 || !synced) {
    if (!synced) errno = e;
    discard_and_fail("cannot flush", tmp);
  }
  failpoint_after(fp);
}

// The rename over the target; failpoint FILE.rename.
void rename_into(const std::string& tmp, const std::string& path, std::string_view kind) {
  const FailAction fp = failpoint(kind, "rename");
  const bool renamed = fp == FailAction::Fail ? (errno = EIO, false) : ::rename(tmp.c_str(), path.c_str()) == 0;
  if (!renamed) {
    const int e = errno;
    ::unlink(tmp.c_str());
    errno = e;
    io_fail("cannot rename into", path);
  }
  failpoint_after(fp);
}

// fsync of the folder, so that the rename is durable; failpoint FILE.dirsync. Folders that
// cannot be synced at all (EINVAL: some network and FUSE file systems) are accepted.
void sync_folder(const std::string& dir, const std::string& path, std::string_view kind) {
  const FailAction fp = failpoint(kind, "dirsync");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) io_fail("cannot open the folder of", path);
  const bool synced = fp == FailAction::Fail ? (errno = EIO, false) : (::fsync(dfd) == 0 || errno == EINVAL);
  const int e = errno;
  ::close(dfd);
  errno = e;
  if (!synced) io_fail("cannot sync the folder after renaming", path);
  failpoint_after(fp);
}
}  // namespace

void write_file_atomic(const std::string& path, const std::string& data) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string tmp = (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  const std::string_view kind = failpoint_file_kind(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_fail("cannot create", tmp);
  write_all(fd, data, tmp, kind);
  sync_and_close(fd, tmp, kind);
  rename_into(tmp, path, kind);
  sync_folder(dir.string(), path, kind);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gaitevo
