#pragma once
// The advisory lock a run holds on its output directory for its whole life,
// so that two runs never write into (or clear) the same directory at once.
// flock() on DIR/.coralsph.lock: the kernel releases it when the process ends
// in any way (SIGKILL included), so a lock file left behind never blocks the
// next run; only a lock that a live process holds does.
#include <string>

namespace coralsph {

// The lock file's name inside the output directory (clear_run keeps it).
inline constexpr const char* kLockFileName = ".coralsph.lock";

// Holds the lock while it lives; moving hands it on, destruction releases it.
struct OutputDirLock {
  int fd = -1;           // the locked lock file; -1: no lock held
  std::string path;      // DIR/.coralsph.lock

  OutputDirLock() = default;
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;
  OutputDirLock(OutputDirLock&& other) noexcept;
  OutputDirLock& operator=(OutputDirLock&& other) noexcept;
  ~OutputDirLock();
  bool held() const { return fd >= 0; }
};

// Creates dir if needed and takes its lock without waiting, writing this
// process's PID, host and start time into the lock file. Throws IoError when
// the directory cannot be created or another process holds the lock (the
// message names the directory and the holder's PID, read from the lock file).
OutputDirLock lock_output_dir(const std::string& dir);

}  // namespace coralsph
