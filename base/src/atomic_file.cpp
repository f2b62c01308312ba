#include "wavanim/base/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "wavanim/base/error.h"

namespace wavanim {

namespace {

constexpr std::string_view kTempTag = ".wavanim-tmp.";

// Temporaries that a signal handler must remove: fixed storage, because a
// handler may only call async-signal-safe functions (unlink, raise).
constexpr int kSlots = 256;
constexpr std::size_t kSlotPath = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 live
  char path[kSlotPath];
};
Slot g_slots[kSlots];

void RemoveTemporariesAndDie(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Installs the handler for signals that still have their default action (an
// application embedding the library keeps its own).
void InstallSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) {
        struct sigaction action {};
        action.sa_handler = &RemoveTemporariesAndDie;
        sigemptyset(&action.sa_mask);
        ::sigaction(sig, &action, nullptr);
      }
    }
  });
}

int RegisterTemporary(const std::string& path) {
  if (path.size() >= kSlotPath) return -1;
  InstallSignalCleanup();
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(2, std::memory_order_release);
      return i;
    }
  }
  return -1;  // more live temporaries than slots: these are not removed on a signal
}

void ReleaseTemporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

bool ProcessIsGone(long pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// Removes temporaries of processes that no longer exist from `folder`, once
// per folder and process (so a folder bake scans each folder once).
void RemoveStaleTemporaries(const std::filesystem::path& folder) {
  static std::mutex mutex;
  static std::set<std::string> cleaned;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!cleaned.insert(folder.string()).second) return;
  }
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t tag = name.find(kTempTag);
    if (name.empty() || name[0] != '.' || tag == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + tag + kTempTag.size(), nullptr, 10);
    if (ProcessIsGone(pid)) std::filesystem::remove(it->path(), ec);
  }
}

std::atomic<unsigned long> g_counter{0};

}  // namespace

bool IsOutputTemporary(std::string_view name) {
  if (name.empty() || name[0] != '.') return false;
  if (name.find(kTempTag) != std::string_view::npos) return true;
  const std::size_t tmp = name.rfind(".tmp.");  // ".NAME.tmp.XXXXXX" of earlier versions
  return tmp != std::string_view::npos && tmp > 0 && name.size() - tmp == 11;
}

OutputSet::~OutputSet() {
  for (const Pending& p : pending_) {
    ::unlink(p.temp.c_str());
    ReleaseTemporary(p.slot);
  }
}

void OutputSet::Add(const std::string& path, std::string_view bytes) {
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  RemoveStaleTemporaries(folder);
  const std::string temp = (folder / ("." + target.filename().string() + std::string(kTempTag) + std::to_string(::getpid()) +
                                      "." + std::to_string(g_counter++)))
                               .string();
  const int slot = RegisterTemporary(temp);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    ReleaseTemporary(slot);
    throw Error(path + ": cannot create a temporary file: " + std::strerror(e));
  }
  std::size_t written = 0;
  bool ok = true;
  while (ok && written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) written += static_cast<std::size_t>(n);
  }
  int e = ok ? 0 : errno;
  if (ok && ::fsync(fd) != 0) ok = false, e = errno;
  if (::close(fd) != 0 && ok) ok = false, e = errno;
  if (!ok) {
    ::unlink(temp.c_str());
    ReleaseTemporary(slot);
    throw Error(path + ": cannot write file: " + std::strerror(e ? e : EIO));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back({temp, path, slot});
}

void OutputSet::Commit() {
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (::rename(pending_[i].temp.c_str(), pending_[i].path.c_str()) != 0) {
      const int e = errno;
      const std::string path = pending_[i].path;
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(i));  // the destructor removes the rest
      throw Error(path + ": cannot write file: " + std::strerror(e));
    }
    ReleaseTemporary(pending_[i].slot);
  }
  pending_.clear();
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  OutputSet outputs;
  outputs.Add(path, bytes);
  outputs.Commit();
}

}  // namespace wavanim
