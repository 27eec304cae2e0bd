#include "base/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "base/errors.hpp"

namespace wmsim {

namespace fs = std::filesystem;

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".partial";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !written) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + ": " + std::strerror(e));
  }
}

namespace {

const char* file_type_name(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string read_file_bounded(const std::string& path, std::size_t max_bytes, std::string_view what) {
  const bool is_stdin = path == "-";
  const std::string name = is_stdin ? std::string("standard input") : path;
  int fd = STDIN_FILENO;
  if (!is_stdin) {
    // stat before open: opening a FIFO without a writer would block for ever.
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      if (errno == ENOENT || errno == ENOTDIR) throw InputError(path + ": no such " + std::string(what));
      throw InputError(path + ": cannot read the " + std::string(what) + " (" + std::strerror(errno) + ")");
    }
    if (!S_ISREG(st.st_mode)) {
      throw InputError(path + ": is " + file_type_name(st.st_mode) + ", not a " + std::string(what) +
                       " (allowed: a regular file, or - for standard input)");
    }
    if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
      throw InputError(path + ": file too large (" + std::to_string(st.st_size) + " bytes; a " + std::string(what) +
                       " is at most " + std::to_string(max_bytes) + " bytes)");
    }
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw InputError(path + ": cannot read the " + std::string(what) + " (" + std::strerror(errno) + ")");
    // The file may have been swapped for something else between stat and open.
    struct stat opened {};
    if (::fstat(fd, &opened) != 0 || !S_ISREG(opened.st_mode)) {
      ::close(fd);
      throw InputError(path + ": is not a regular file, not a " + std::string(what));
    }
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int e = errno;
      if (!is_stdin) ::close(fd);
      throw InputError(name + ": cannot read the " + std::string(what) + " (" + std::strerror(e) + ")");
    }
    if (r == 0) break;
    if (text.size() + static_cast<std::size_t>(r) > max_bytes) {
      if (!is_stdin) ::close(fd);
      throw InputError(name + ": too large (more than " + std::to_string(max_bytes) + " bytes; a " + std::string(what) +
                       " is at most " + std::to_string(max_bytes) + " bytes)");
    }
    text.append(buf, static_cast<std::size_t>(r));
  }
  if (!is_stdin) ::close(fd);
  return text;
}

// ----- locks ------------------------------------------------------------------------------------

FolderLock& FolderLock::operator=(FolderLock&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
  fd_ = -1;
}

FolderLock FolderLock::try_acquire(const std::string& path, bool is_folder, double wait_s, bool shared) {
  const int flags = is_folder ? (O_RDONLY | O_DIRECTORY | O_CLOEXEC) : (O_RDWR | O_CREAT | O_CLOEXEC);
  const auto deadline_ns = static_cast<long long>(wait_s * 1e9);
  long long waited_ns = 0;
  for (;;) {
    const int fd = ::open(path.c_str(), flags, 0644);
    if (fd < 0 && is_folder && errno == ENOENT) return FolderLock();  // renamed away: the caller retries
    if (fd < 0) throw std::runtime_error("cannot open " + path + " to lock it: " + std::strerror(errno));
    if (::flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) == 0) {
      // The path must still name what was locked: a holder may have renamed or removed it between
      // our open and our flock, and then the lock guards nothing.
      struct stat a {
      }, b{};
      if (::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
        return FolderLock(fd);
      }
      ::close(fd);
      if (is_folder && !fs::exists(path)) return FolderLock();  // the folder went away: the caller retries
      continue;
    }
    const int e = errno;
    ::close(fd);
    if (e != EWOULDBLOCK && e != EINTR) throw std::runtime_error("cannot lock " + path + ": " + std::strerror(e));
    if (waited_ns >= deadline_ns) return FolderLock();
    struct timespec ts {
      0, 20'000'000
    };
    ::nanosleep(&ts, nullptr);
    waited_ns += 20'000'000;
  }
}

FolderLock hold_for_reading(const std::string& dir, std::string_view what, double wait_s) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": no such " + std::string(what) + " folder");
  FolderLock lock = FolderLock::try_acquire(dir, true, wait_s, true);
  if (!lock.held()) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError(dir + ": no such " + std::string(what) +
                       " folder (it was replaced or removed while being opened)");
    }
    throw FolderBusy(dir + ": being replaced by a new " + std::string(what) + "; read it when that has finished");
  }
  return lock;
}

bool remove_after_readers(const std::string& dir, double wait_s) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    fs::remove(dir, ec);  // a stray file under the name, or nothing
    return true;
  }
  const FolderLock readers = FolderLock::try_acquire(dir, true, wait_s);
  if (!readers.held() && fs::exists(dir, ec)) return false;
  fs::remove_all(dir, ec);
  if (ec) throw std::runtime_error("cannot remove the earlier result in " + dir + ": " + ec.message());
  return true;
}

namespace {

char g_partial_path[4096];
volatile sig_atomic_t g_partial_armed = 0;
struct sigaction g_partial_old_int {
}, g_partial_old_term{};

extern "C" void remove_partial_and_exit(int sig) {
  if (g_partial_armed) ::unlink(g_partial_path);
  ::_exit(128 + sig);
}

}  // namespace

PartialFileGuard::PartialFileGuard(const std::string& path) {
  const std::size_t n = std::min(path.size(), sizeof g_partial_path - 1);
  std::memcpy(g_partial_path, path.data(), n);
  g_partial_path[n] = '\0';
  g_partial_armed = 1;
  struct sigaction sa {};
  sa.sa_handler = remove_partial_and_exit;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &g_partial_old_int);
  sigaction(SIGTERM, &sa, &g_partial_old_term);
}

PartialFileGuard::~PartialFileGuard() {
  sigaction(SIGINT, &g_partial_old_int, nullptr);
  sigaction(SIGTERM, &g_partial_old_term, nullptr);
  g_partial_armed = 0;
}

// ----- staged folders -----------------------------------------------------------------------------

namespace {

std::string clean_folder_name(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.has_filename() == false) p = p.parent_path();  // "out/run/" names "out/run"
  const std::string leaf = p.filename().string();
  if (dir.empty() || leaf.empty() || leaf == "." || leaf == ".." || p == p.root_path()) {
    throw InputError(dir +
                     ": not a folder name that a result can be written under; name a new or earlier result's folder");
  }
  return p.string();
}

}  // namespace

StagedFolder::StagedFolder(const std::string& dir, std::string_view what,
                           const std::function<bool(const std::string&)>& replaceable)
    : dir_(clean_folder_name(dir)), staging_(dir_ + ".partial") {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) throw InputError(dir + ": exists and is not a folder");
  const fs::path parent = fs::path(dir_).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw InputError(parent.string() + ": cannot create the folder (" + ec.message() + ")");
  }
  // Claim the staging folder: create it (or take over one a killed writer left) and lock it.
  for (int attempt = 0; !lock_.held(); ++attempt) {
    if (attempt > 100) throw std::runtime_error("cannot claim " + staging_ + ": it keeps being replaced");
    if (fs::exists(staging_, ec) && !fs::is_directory(staging_, ec)) {
      throw InputError(staging_ + ": exists and is not a folder; remove it to write " + dir_);
    }
    fs::create_directory(staging_, ec);
    if (ec) throw InputError(staging_ + ": cannot create the folder (" + ec.message() + ")");
    // A writer that is finishing lets go within a moment: wait for it, briefly, and say so.
    lock_ = FolderLock::try_acquire(staging_, true, 0.0);
    if (!lock_.held()) {
      const auto start = std::chrono::steady_clock::now();
      lock_ = FolderLock::try_acquire(staging_, true, 2.0);
      waited_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    if (!lock_.held() && fs::exists(staging_, ec)) {
      throw FolderBusy(dir_ + ": another " + std::string(what) + " is running in this folder (" + staging_ +
                       " is locked)");
    }
  }
  // A constructor that throws runs no destructor: the claimed staging folder goes here.
  try {
    claim(replaceable, what);
  } catch (...) {
    fs::remove_all(staging_, ec);
    throw;
  }
}

void StagedFolder::claim(const std::function<bool(const std::string&)>& replaceable, std::string_view what) {
  std::error_code ec;
  // What DIR holds must be an earlier result only: never delete what wmsim did not write.
  if (fs::is_directory(dir_, ec)) {
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (!replaceable(name) || entry.is_directory()) {
        throw InputError(dir_ + ": holds " + name + ", which is not a file of a " + std::string(what) + "; a " +
                         std::string(what) + " replaces its folder whole, so move that away or choose another folder");
      }
    }
  }
  for (const auto& entry : fs::directory_iterator(staging_)) fs::remove_all(entry.path());
  replaced_ = fs::is_directory(dir_, ec);
  // Readers of the earlier result (render, export, plot) finish first: they see it whole.
  if (!remove_after_readers(dir_)) {
    throw FolderBusy(dir_ + ": being read (a render, export or plot of the earlier " + std::string(what) +
                     " is running); write it when that has finished");
  }
}

StagedFolder::~StagedFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedFolder::commit() {
  std::error_code ec;
  fs::rename(staging_, dir_, ec);
  if (ec) throw std::runtime_error("cannot move the finished " + staging_ + " to " + dir_ + ": " + ec.message());
  committed_ = true;
  lock_.release();
}

}  // namespace wmsim
