#include "haptic_exploration/common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace haptic_exploration {
namespace {

[[noreturn]] void failWith(const std::string& what, const std::string& file, int error) {
  throw std::runtime_error(what + " '" + file + "': " + std::strerror(error));
}

// Closes the descriptor and removes the temporary file unless the save completed.
class PartialFile {
 public:
  PartialFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;
  ~PartialFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  void closeChecked() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) failWith("cannot close", path_, errno);
  }
  void commit() { committed_ = true; }

 private:
  std::string path_;
  int fd_;
  bool committed_ = false;
};

void fsyncFolderOf(const std::string& path) {
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) failWith("cannot open folder", folder.string(), errno);
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0 && error != EINVAL) failWith("cannot sync folder", folder.string(), error);
}

}  // namespace

std::string partialFilePath(const std::string& path) { return path + ".partial"; }

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  if (path.empty()) throw std::invalid_argument("writeFileAtomically: empty path");
  const std::string tmp = partialFilePath(path);
  int fd = -1;
  // A second saver of the same path waits for the lock. If the first one renamed the file in the
  // meantime, the locked inode is now `path` itself: open the temporary name again.
  for (;;) {
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) failWith("cannot create temporary file", tmp, errno);
    if (::flock(fd, LOCK_EX) != 0) {
      const int error = errno;
      ::close(fd);
      failWith("cannot lock", tmp, error);
    }
    struct stat opened {};
    struct stat named {};
    if (::fstat(fd, &opened) == 0 && ::stat(tmp.c_str(), &named) == 0 &&
        opened.st_ino == named.st_ino && opened.st_dev == named.st_dev) {
      break;
    }
    ::close(fd);
  }
  PartialFile partial(tmp, fd);
  struct stat opened {};
  if (::fstat(fd, &opened) == 0 && S_ISREG(opened.st_mode) && ::ftruncate(fd, 0) != 0) {
    failWith("cannot truncate", tmp, errno);
  }
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (w < 0) {
      if (errno == EINTR) continue;
      failWith("cannot write", tmp, errno);
    }
    written += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) failWith("cannot sync", tmp, errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    failWith("cannot rename to '" + path + "'", tmp, errno);
  partial.commit();
  partial.closeChecked();
  fsyncFolderOf(path);
}

void renameDurably(const std::string& from, const std::string& to) {
  if (::rename(from.c_str(), to.c_str()) != 0)
    failWith("cannot rename to '" + to + "'", from, errno);
  fsyncFolderOf(to);
}

bool reclaimPartialFile(const std::string& path) {
  const std::string tmp = partialFilePath(path);
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    if (errno == ENOENT) return false;
    failWith("cannot open leftover temporary file", tmp, errno);
  }
  bool removed = false;
  // A save in progress holds the lock (writeFileAtomically): its file is not a leftover. The
  // inode check skips a file that was renamed into place while we waited for nothing.
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    struct stat opened {};
    struct stat named {};
    if (::fstat(fd, &opened) == 0 && ::stat(tmp.c_str(), &named) == 0 &&
        opened.st_ino == named.st_ino && opened.st_dev == named.st_dev) {
      if (::unlink(tmp.c_str()) != 0 && errno != ENOENT) {
        const int error = errno;
        ::close(fd);
        failWith("cannot remove leftover temporary file", tmp, error);
      }
      removed = true;
    }
  }
  ::close(fd);
  return removed;
}

}  // namespace haptic_exploration
