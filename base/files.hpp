#pragma once
// Files and folders that never look finished when they are not.
//
// - write_file_atomically: whole-file output through PATH.partial, renamed to PATH once complete.
// - read_file_bounded: input of at most a given size, from a regular file or standard input only.
// - FolderLock: an exclusive flock(2) on a file or folder, released by the kernel when its
//   holder dies, so a killed holder never blocks the next one.
// - StagedFolder: a folder built under DIR.partial/ and renamed to DIR when complete, so a folder
//   under its real name is whole.

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace wmsim {

// Writes `bytes` to `path` through `path`.partial. Throws std::runtime_error naming the file when
// it cannot be written or renamed; the .partial file is removed then.
void write_file_atomically(const std::string& path, std::string_view bytes);

// The whole content of `path` ("-": standard input), which must be a regular file (or standard
// input of any type) of at most max_bytes. Reads through a bounded buffer, so a device or a pipe
// that never ends costs at most max_bytes. `what` names the file's role in messages ("scenario
// file"). InputError naming the path: missing, a folder, a FIFO, a device or a socket, too large,
// unreadable.
std::string read_file_bounded(const std::string& path, std::size_t max_bytes, std::string_view what);

// An exclusive lock on `path` (a file, created if missing, or an existing folder).
class FolderLock {
 public:
  FolderLock() = default;
  // Tries to lock for up to wait_s seconds (a holder that is dying lets go within that time);
  // returns a lock that is held() or not.
  // shared: a lock many holders may have at once (and that excludes an exclusive one).
  static FolderLock try_acquire(const std::string& path, bool is_folder, double wait_s, bool shared = false);
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&& o) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  bool held() const { return fd_ >= 0; }
  void release();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// A reader's hold on a finished result's folder (a run being rendered, exported or plotted): a
// shared lock on the folder itself, which a writer replacing the folder takes exclusively first,
// so a reader sees the whole result or none. An InputError when the folder does not exist (or
// went away); a FolderBusy when a writer has held it for `wait_s`.
FolderLock hold_for_reading(const std::string& dir, std::string_view what, double wait_s = 2.0);

// Removes the folder of an earlier result once its readers (hold_for_reading) have let go,
// waiting up to `wait_s`: false, and nothing removed, when one still reads; true when it is gone
// (or was never there; a file under its name is removed). std::runtime_error when it cannot be removed.
bool remove_after_readers(const std::string& dir, double wait_s = 2.0);

// While it lives, SIGINT and SIGTERM remove `path` (a .partial file being written) before the
// process ends with 128 + the signal, so an interrupted writer leaves nothing behind. One at a time.
class PartialFileGuard {
 public:
  explicit PartialFileGuard(const std::string& path);
  ~PartialFileGuard();
  PartialFileGuard(const PartialFileGuard&) = delete;
  PartialFileGuard& operator=(const PartialFileGuard&) = delete;
};

// A folder DIR written as a whole. The constructor claims DIR:
//  - DIR.partial/ is created (or reused from a killed writer) and locked, waiting up to 2 s for a
//    writer that is finishing; if another live process holds it still, a FolderBusy "DIR: another
//    <what> is running in this folder (DIR.partial is locked)";
//  - if DIR exists it must be a folder whose every entry `replaceable(name)` accepts (the files of
//    an earlier result): anything else is an InputError naming the entry, and nothing is touched;
//    it is removed under an exclusive lock, after any reader (hold_for_reading) has let go
//    (FolderBusy when one still reads after 2 s);
//  - DIR.partial/ is emptied and DIR is removed, so an interrupted or failed writer leaves no
//    earlier result behind that could be taken for the new one.
// The writer puts its files into path(); commit() renames DIR.partial to DIR. Destroyed
// uncommitted, the staging folder is removed. A writer killed outright leaves only DIR.partial/,
// which is never taken for a result and is cleared by the next writer.
class StagedFolder {
 public:
  StagedFolder(const std::string& dir, std::string_view what,
               const std::function<bool(const std::string&)>& replaceable);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::string& path() const { return staging_; }  ///< DIR.partial
  const std::string& final_path() const { return dir_; }
  // How long the claim waited for another writer of DIR to let go (0: it did not), and whether
  // an earlier result in DIR was replaced: a writer that waited and replaced says so.
  double waited_s() const { return waited_s_; }
  bool replaced() const { return replaced_; }
  // Renames the staging folder to DIR; std::runtime_error if that fails.
  void commit();

 private:
  void claim(const std::function<bool(const std::string&)>& replaceable, std::string_view what);
  std::string dir_, staging_;
  FolderLock lock_;
  bool committed_ = false;
  double waited_s_ = 0;
  bool replaced_ = false;
};

}  // namespace wmsim
