#include "codec/io/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <random>

namespace vdpm {
namespace {

std::string Errno(int error) { return std::strerror(error); }

Status WriteAll(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Status::Error(Errno(n < 0 ? errno : EIO));
    data += n;
    size -= static_cast<size_t>(n);
  }
  return Status();
}

bool SameFile(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

bool IsStandardOutput(const struct stat& st) {
  struct stat out;
  return ::fstat(STDOUT_FILENO, &out) == 0 && SameFile(out, st);
}

// The temporary files the signal handler removes. A slot's path is complete
// before its state says kReady, and the state is cleared only after the file
// is renamed or removed; lock-free atomics are safe to read in a handler.
enum SlotState : int { kFree, kClaimed, kReady };
struct Slot {
  std::atomic<int> state{kFree};
  char path[4096];
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slot states");
constexpr int kSlots = 16;
Slot g_slots[kSlots];

int ClaimSlot(const std::string& path) {
  if (path.size() >= sizeof g_slots[0].path) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kClaimed)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      return i;
    }
  }
  return -1;  // more temporary files at once than slots: these stay unregistered
}

const int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

void RemoveTemporariesAndDie(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kReady) ::unlink(s.path);
  // SA_RESETHAND restored the default action: die of the signal as before.
  ::raise(sig);
}

// Blocks the cleanup signals while a temporary file is created and
// registered, so that no signal falls between the two.
class BlockCleanupSignals {
 public:
  BlockCleanupSignals() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kCleanupSignals) sigaddset(&set, sig);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~BlockCleanupSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

enum class OutputKind { kReplace, kDirect, kStandardOutput };

// What WriteOutputFile does with `path` (file_io.h), with `*target` the file
// it names (symbolic links followed) when that exists.
StatusOr<OutputKind> Classify(const std::string& path, struct stat* target, bool* exists) {
  struct stat link;
  *exists = false;
  if (::lstat(path.c_str(), &link) != 0) {
    if (errno == ENOENT) return OutputKind::kReplace;
    return Status::Error("cannot write " + path + ": " + Errno(errno));
  }
  *exists = ::stat(path.c_str(), target) == 0;
  if (*exists && IsStandardOutput(*target)) return OutputKind::kStandardOutput;
  if (S_ISREG(link.st_mode)) return OutputKind::kReplace;
  const mode_t mode = S_ISLNK(link.st_mode) && *exists ? target->st_mode : link.st_mode;
  if (S_ISCHR(mode) || S_ISFIFO(mode)) return OutputKind::kDirect;
  const char* what = S_ISLNK(link.st_mode) ? "is a symbolic link (not replacing it; name its target)"
                     : S_ISDIR(mode)       ? "is a directory"
                     : S_ISBLK(mode)       ? "is a block device"
                     : S_ISSOCK(mode)      ? "is a socket"
                                           : "is not a regular file";
  return Status::Error("cannot write " + path + ": " + what);
}

Status WriteDirectly(const std::string& path, const std::vector<uint8_t>& bytes) {
  int fd;
  do fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  while (fd < 0 && errno == EINTR);
  if (fd < 0) return Status::Error("cannot write " + path + ": " + Errno(errno));
  struct stat st;
  Status written = ::fstat(fd, &st) != 0                    ? Status::Error(Errno(errno))
                   : !S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode) ? Status::Error("changed while opened")
                                                                   : WriteAll(fd, bytes.data(), bytes.size());
  if (::close(fd) != 0 && written.ok()) written = Status::Error(Errno(errno));
  return written.Context("cannot write " + path);
}

}  // namespace

StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path) {
  int fd;
  do fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  while (fd < 0 && errno == EINTR);
  if (fd < 0) return Status::Error("cannot open " + path + ": " + Errno(errno));
  std::vector<uint8_t> bytes;
  struct stat st;
  int error = ::fstat(fd, &st) != 0 ? errno : S_ISDIR(st.st_mode) ? EISDIR : 0;
  // One byte more than the size, so that the read that finds the end needs no
  // reallocation.
  if (!error && S_ISREG(st.st_mode)) bytes.reserve(static_cast<size_t>(st.st_size) + 1);
  while (!error) {
    const size_t have = bytes.size(), chunk = bytes.capacity() > have ? bytes.capacity() - have : size_t{1} << 16;
    bytes.resize(have + chunk);
    const ssize_t n = ::read(fd, bytes.data() + have, chunk);
    bytes.resize(have + static_cast<size_t>(std::max<ssize_t>(n, 0)));
    if (n == 0) break;
    if (n < 0 && errno != EINTR) error = errno;
  }
  ::close(fd);
  if (error) return Status::Error("cannot read " + path + ": " + Errno(error));
  return bytes;
}

StatusOr<std::string> ResolveFileInside(const std::string& directory, const std::string& name) {
  char buf[PATH_MAX];
  const std::string root = realpath(directory.empty() ? "." : directory.c_str(), buf) ? buf : "";
  if (root.empty() || name.empty() || name[0] == '/') return Status::Error(name + " is not inside the document's directory");
  char resolved_buf[PATH_MAX];
  if (!realpath((root + "/" + name).c_str(), resolved_buf)) return Status::Error(name + " not found");
  const std::string resolved = resolved_buf;
  struct stat st;
  if (resolved.compare(0, root.size() + 1, root + "/") != 0 || ::stat(resolved.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    return Status::Error(name + " is not a regular file inside the document's directory");
  if (st.st_size > (1ll << 30)) return Status::Error(name + " is larger than 1 GiB");
  return resolved;
}

StatusOr<std::vector<uint8_t>> ReadFileInside(const std::string& directory, const std::string& name) {
  auto resolved = ResolveFileInside(directory, name);
  if (!resolved.ok()) return resolved.status();
  return ReadFileBytes(resolved.value());
}

StatusOr<TemporaryFile> TemporaryFile::CreateBeside(const std::string& target) {
  static const char kLetters[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device random;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string path = target + ".tmp-";
    for (int i = 0; i < 10; ++i) path += kLetters[random() % (sizeof kLetters - 1)];
    BlockCleanupSignals blocked;
    const int slot = ClaimSlot(path);
    // O_EXCL: a file or symbolic link already at the name is never opened.
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    const int error = errno;
    if (fd >= 0) {
      if (slot >= 0) g_slots[slot].state.store(kReady, std::memory_order_release);
      return TemporaryFile(target, std::move(path), fd, slot);
    }
    if (slot >= 0) g_slots[slot].state.store(kFree);
    if (error != EEXIST && error != EINTR) return Status::Error("cannot write " + target + ": " + Errno(error));
  }
  return Status::Error("cannot write " + target + ": no unused temporary name beside it");
}

TemporaryFile::TemporaryFile(TemporaryFile&& other) noexcept
    : target_(std::move(other.target_)), path_(std::move(other.path_)), fd_(other.fd_), slot_(other.slot_) {
  other.fd_ = -1;
  other.slot_ = -1;
  other.path_.clear();
}

TemporaryFile::~TemporaryFile() { Discard(); }

void TemporaryFile::Discard() {
  if (fd_ >= 0) ::close(fd_);
  if (!path_.empty()) ::unlink(path_.c_str());
  if (slot_ >= 0) g_slots[slot_].state.store(kFree);
  fd_ = slot_ = -1;
  path_.clear();
}

Status TemporaryFile::Write(const uint8_t* data, size_t size) {
  if (fd_ < 0) return Status::Error("cannot write " + target_ + ": temporary file closed");
  return WriteAll(fd_, data, size).Context("cannot write " + target_);
}

Status TemporaryFile::RenameOverTarget() {
  Status st;
  if (fd_ < 0) st = Status::Error("temporary file closed");
  else if (::close(fd_) != 0) st = Status::Error(Errno(errno));
  fd_ = -1;
  // Only over a regular file or nothing: what is there may have changed
  // since the caller looked.
  struct stat now;
  if (st.ok() && ::lstat(target_.c_str(), &now) == 0 && !S_ISREG(now.st_mode))
    st = Status::Error("is no longer a regular file (not replacing it)");
  if (st.ok() && ::rename(path_.c_str(), target_.c_str()) != 0) st = Status::Error(Errno(errno));
  if (st.ok()) path_.clear();  // renamed: nothing to remove
  Discard();
  return st.Context("cannot write " + target_);
}

Status WriteOutputFile(const std::string& path, const std::vector<uint8_t>& bytes) {
  struct stat target;
  bool exists;
  auto kind = Classify(path, &target, &exists);
  if (!kind.ok()) return kind.status();
  if (*kind == OutputKind::kStandardOutput)
    return WriteAll(STDOUT_FILENO, bytes.data(), bytes.size()).Context("cannot write " + path);
  if (*kind == OutputKind::kDirect) return WriteDirectly(path, bytes);
  auto file = TemporaryFile::CreateBeside(path);
  if (!file.ok()) return file.status();
  VDPM_RETURN_IF_ERROR(file->Write(bytes.data(), bytes.size()));
  return file->RenameOverTarget();
}

Status CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs) {
  struct stat target;
  bool exists;
  auto kind = Classify(path, &target, &exists);
  if (!kind.ok()) return kind.status();
  // Devices are shared (a terminal is both /dev/stdin and /dev/stdout):
  // only a regular file can be an input that the output would destroy.
  if (!exists || !S_ISREG(target.st_mode)) return Status();
  for (const std::string& input : inputs) {
    struct stat in;
    if (::stat(input.c_str(), &in) == 0 && SameFile(in, target))
      return Status::Error("cannot write " + path + ": it is the input " + input);
  }
  return Status();
}

bool IsStandardOutput(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && IsStandardOutput(st);
}

void RemoveTemporaryFilesOnSignal() {
  for (int sig : kCleanupSignals) {
    struct sigaction old;
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;  // e.g. under nohup
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = RemoveTemporariesAndDie;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    ::sigaction(sig, &action, nullptr);
  }
}

}  // namespace vdpm
