#include "sim/sweep_runner.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "base/errors.hpp"
#include "model/run_layout.hpp"
#include "base/files.hpp"
#include "base/process.hpp"
#include "sim/provenance.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

// ----- signals -----------------------------------------------------------------------------

volatile sig_atomic_t g_stop_signal = 0;
volatile sig_atomic_t g_signal_count = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
  g_signal_count = g_signal_count + 1;
}

class SignalGuard {
 public:
  SignalGuard() {
    g_stop_signal = 0;
    g_signal_count = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a signal cuts the parent's sleep short
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// ----- the worker process ------------------------------------------------------------------

constexpr std::size_t kMaxMessage = 4000;  // below the pipe buffer, so a worker never blocks on it

// The worker dies with the sweep, even when the sweep is killed outright (SIGKILL), so no worker
// outlives it and keeps its lock or its run folder (fork_child).
[[noreturn]] void run_child(const SweepJob& job, const SweepCallback& run_job, int msg_fd, double cpu_limit_s) {
  // The worker stops on the default action of SIGINT and SIGTERM, and of SIGXCPU past its limit.
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGXCPU, &sa, nullptr);
  if (cpu_limit_s > 0) {
    const auto soft = static_cast<rlim_t>(std::ceil(cpu_limit_s));
    const struct rlimit limit { soft, soft + 5 };  // SIGXCPU at the soft limit; SIGKILL 5 s later
    ::setrlimit(RLIMIT_CPU, &limit);
  }
  int status = 1;
  std::string message;
  try {
    const int rc = run_job(job);
    status = rc < 0 || rc > 255 ? 1 : rc;
    if (status != 0) message = "the run returned exit status " + std::to_string(rc);
  } catch (const InputError& e) {
    status = 2;
    message = e.what();
  } catch (const std::exception& e) {
    status = 1;
    message = e.what();
  } catch (...) {
    status = 1;
    message = "unknown exception";
  }
  if (message.size() > kMaxMessage) message.resize(kMaxMessage);
  write_message(msg_fd, message);
  std::fflush(nullptr);
  ::_exit(status);
}

struct Running {
  std::size_t job = 0;
  pid_t pid = -1;
  int msg_fd = -1;
};

std::string read_all(int fd) {
  std::string s;
  read_messages(fd, s);
  return s;
}

double cpu_seconds(const struct rusage& u) {
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    return "killed by signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
  }
  return "status " + std::to_string(status);
}

// ----- progress ----------------------------------------------------------------------------

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long long t = std::llround(s);
  char buf[64];
  if (t < 60) {
    std::snprintf(buf, sizeof buf, "%lld s", t);
  } else if (t < 3600) {
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", t / 3600, (t % 3600) / 60);
  }
  return buf;
}

// Progress is reported against the wall clock, which never enters a run's outputs.
class Progress {
 public:
  Progress(ProgressStyle style, std::FILE* out, std::size_t total, std::size_t skipped,
           const std::vector<std::pair<std::string, std::size_t>>& stale)
      : style_(style), out_(out), total_(total), skipped_(skipped), start_(std::chrono::steady_clock::now()) {
    if (style_ == ProgressStyle::automatic)
      style_ = ::isatty(::fileno(out_)) ? ProgressStyle::bar : ProgressStyle::lines;
    if (style_ != ProgressStyle::none && skipped_ > 0) {
      std::fprintf(out_, "%zu of %zu runs already finished, skipped\n", skipped_, total_);
    }
    if (style_ != ProgressStyle::none) {
      for (const auto& [why, n] : stale) std::fprintf(out_, "%zu finished run(s) %s: run again\n", n, why.c_str());
    }
    std::fflush(out_);
  }

  void finished(const std::string& name) {
    ++done_;
    if (style_ == ProgressStyle::lines) {
      std::fprintf(out_, "[%zu/%zu] %s done (ETA %s)\n", skipped_ + done_, total_, name.c_str(), eta().c_str());
      std::fflush(out_);
    } else if (style_ == ProgressStyle::bar) {
      draw(true);
    }
  }

  void message(const std::string& line) {
    if (style_ == ProgressStyle::none) return;
    if (style_ == ProgressStyle::bar) std::fputs("\r\033[K", out_);
    std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
    if (style_ == ProgressStyle::bar) draw(true);
  }

  void tick(std::size_t running) {
    running_ = running;
    if (style_ == ProgressStyle::bar) draw(false);
  }

  void end() {
    if (style_ == ProgressStyle::bar && drawn_) {
      draw(true);
      std::fputc('\n', out_);
      std::fflush(out_);
    }
  }

 private:
  std::string eta() const {
    const std::size_t remaining = total_ - skipped_ - done_;
    if (remaining == 0) return "0 s";
    if (done_ == 0) return "--";
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return format_duration(elapsed / static_cast<double>(done_) * static_cast<double>(remaining));
  }

  void draw(bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    drawn_ = true;
    constexpr int kWidth = 30;
    const std::size_t finished = skipped_ + done_;
    const double frac = total_ ? static_cast<double>(finished) / static_cast<double>(total_) : 1.0;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '-');
    std::fprintf(out_, "\r\033[K[%s] %zu/%zu %3d %%  %zu running  ETA %s", bar.c_str(), finished, total_,
                 static_cast<int>(frac * 100.0), running_, eta().c_str());
    std::fflush(out_);
  }

  ProgressStyle style_;
  std::FILE* out_;
  std::size_t total_, skipped_, done_ = 0, running_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_{};
  bool drawn_ = false;
};

void sleep_ms(int ms) {
  struct timespec ts {
    0, static_cast<long>(ms) * 1000000L
  };
  ::nanosleep(&ts, nullptr);  // a signal ends it early, which is what we want
}

}  // namespace

// ----- running -----------------------------------------------------------------------------

std::string sweep_lock_path(const std::string& dir) { return (fs::path(dir) / ".sweep.lock").string(); }

unsigned available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return static_cast<unsigned>(n);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

void check_layout(const std::vector<SweepJob>& jobs, const SweepOptions& options) {
  if (options.dir.empty()) throw std::invalid_argument("run_sweep: no sweep folder");
  const fs::path runs_dir = (fs::path(options.dir) / "runs").lexically_normal();
  // A run folder is cleared before its run, so it must be where the layout puts it.
  const std::string* checked = nullptr;  // the last runs_dir found right (jobs share a few)
  for (const auto& j : jobs) {
    if (checked == &j.runs_dir()) continue;
    if (fs::path(j.runs_dir()).lexically_normal() != runs_dir) {
      throw std::invalid_argument("run_sweep: run folder " + j.run_dir() + " is not under " + runs_dir.string());
    }
    checked = &j.runs_dir();
  }
  // No folder twice: the folders' hashes sorted (8 bytes a job, not a set of names), and the
  // names compared where two hashes meet.
  std::vector<std::pair<std::uint64_t, std::size_t>> hashes(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) hashes[i] = {std::hash<std::string>{}(jobs[i].folder()), i};
  std::sort(hashes.begin(), hashes.end());
  for (std::size_t i = 1; i < hashes.size(); ++i) {
    for (std::size_t k = i; k-- > 0 && hashes[k].first == hashes[i].first;) {
      const std::string f = jobs[hashes[i].second].folder();
      if (f == jobs[hashes[k].second].folder()) throw InputError("sweep: run " + f + " listed twice");
    }
  }
}

// Why a job's run folder does not hold a run the sweep can keep: "" if it does; "unfinished"; or
// why a finished run is stale (made from another scenario, by other code, or without the samples
// asked for). `reused`: set when the run is stale only for its code and options.reuse_stale keeps it.
std::string why_not_kept(const SweepJob& job, const SweepOptions& options, bool* reused = nullptr) {
  if (!is_finished_run(job.run_dir())) return "unfinished";
  if (!made_from_scenario(job)) return "made from another scenario";
  if (options.require_samples && !fs::is_regular_file(fs::path(job.run_dir()) / run_layout::kErrorsBin)) {
    return "recorded without its samples, errors.bin";
  }
  if (options.code_identity) {
    std::string why;
    try {
      why = code_difference(read_provenance(job.run_dir()), options.code_identity(job));
    } catch (const InputError& e) {
      why = std::string("its provenance cannot be read (") + e.what() + ")";
    }
    if (!why.empty()) {
      if (!options.reuse_stale) return why;
      if (reused) *reused = true;
    }
  }
  return "";
}

void count_reason(std::vector<std::pair<std::string, std::size_t>>& reasons, const std::string& why) {
  for (auto& [r, n] : reasons) {
    if (r == why) {
      ++n;
      return;
    }
  }
  reasons.emplace_back(why, 1);
}

// Whether another live process holds the run's staging folder.
bool running_elsewhere(const SweepJob& job) {
  const std::string partial = job.run_dir() + ".partial";
  if (!fs::is_directory(partial)) return false;
  return !FolderLock::try_acquire(partial, true, 0.0).held() && fs::is_directory(partial);
}

// DIR/sweep.yaml, under the folder's lock. Shards of one grid write the same bytes; a shard of
// another grid is refused before it touches anything.
void write_definition(const SweepOptions& options) {
  if (options.grid.variants.empty()) return;
  const std::string text = sweep_definition_yaml(options.grid);
  const fs::path path = fs::path(options.dir) / kSweepFile;
  // Shards starting together hold the folder's lock shared: the definition has a lock of its own,
  // so one of them writes it while the others wait and then find it written.
  const std::string def_lock = (fs::path(options.dir) / ".sweep.yaml.lock").string();
  const FolderLock lock = FolderLock::try_acquire(def_lock, false, 30.0);
  if (!lock.held()) throw std::runtime_error(def_lock + ": still locked after 30 s");
  if (options.shard && fs::is_regular_file(path)) {
    if (read_file_bounded(path.string(), 64u << 20, "sweep definition") == text) return;
    throw InputError(path.string() +
                     " holds another grid than this shard's (variants, networks, seeds or axes "
                     "differ); the shards of one sweep must be given the same grid (run the sweep unsharded, or "
                     "--collect, to replace it)");
  }
  write_sweep_definition(options.dir, options.grid);
}

}  // namespace

SweepResult run_sweep(const std::vector<SweepJob>& jobs, const SweepOptions& options, const SweepCallback& run_job) {
  check_layout(jobs, options);
  fs::create_directories(fs::path(options.dir) / "runs");
  // One sweep at a time per folder: two would clear each other's runs. Shards of one grid share
  // the folder (their runs are disjoint), so they share the lock.
  // The workers share the lock (they inherit it across fork) and die with the sweep, so the lock
  // is free as soon as a killed sweep's workers are gone: a resume waits for that, briefly.
  const std::string lock_path = sweep_lock_path(options.dir);
  const FolderLock lock = FolderLock::try_acquire(lock_path, false, options.lock_wait_s, options.shard);
  if (!lock.held()) {
    throw FolderBusy(options.dir + ": another sweep is running in this folder (" + lock_path + " is locked" +
                     (options.shard ? " by a sweep that is not a shard, or by --collect)" : ")"));
  }

  write_definition(options);
  // The plan --status compares finished runs with: the whole grid's, so not a shard's.
  if (!options.shard && !options.grid.variants.empty() && !jobs.empty() && jobs.front().scenario_hash != 0) {
    write_sweep_plan(options.dir, jobs);
  }
  // A summary of an earlier grid must not outlive this sweep if it stops early.
  fs::remove(fs::path(options.dir) / run_layout::kSummary);

  const unsigned workers = options.jobs ? options.jobs : available_cpus();

  SweepResult result;
  result.total = jobs.size();
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    bool reused = false;
    const std::string why = why_not_kept(jobs[i], options, &reused);
    if (why.empty()) {
      ++result.skipped;
      result.reused_stale += reused ? 1 : 0;
      continue;
    }
    if (why != "unfinished") {
      ++result.stale;
      count_reason(result.stale_reasons, why);
    }
    pending.push_back(i);
  }

  std::FILE* out = options.progress_stream ? options.progress_stream : stderr;
  if (result.reused_stale > 0) {
    std::fprintf(out,
                 "wmsim: warning: --reuse-stale: %zu finished run(s) made by other code than this wmsim's are kept, "
                 "not run again; their numbers are not this code's\n",
                 result.reused_stale);
  }
  Progress progress(options.progress, out, result.total, result.skipped, result.stale_reasons);
  std::vector<Running> running;
  std::vector<std::pair<std::string, std::string>> failures;  // (run name, message)
  bool bad_input = false;
  std::size_t next = 0;
  int stop_signal = 0;
  bool stopping = false;  // workers are being stopped on purpose: their ends are no failures

  {
    SignalGuard guard;

    const auto reap = [&](Running& r, int status, const struct rusage& usage) {
      const std::string message = read_all(r.msg_fd);
      ::close(r.msg_fd);
      const SweepJob& job = jobs[r.job];
      if (stopping) {
        // Stopped on purpose: the run stays unfinished unless it completed first.
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && is_finished_run(job.run_dir())) ++result.ran;
        return;
      }
      std::string why;
      // SIGXCPU comes only from the limit; SIGKILL from it 5 s later, or from anything else.
      if (WIFSIGNALED(status) && options.run_cpu_limit_s > 0 &&
          (WTERMSIG(status) == SIGXCPU ||
           (WTERMSIG(status) == SIGKILL && cpu_seconds(usage) >= std::ceil(options.run_cpu_limit_s)))) {
        why = "stopped past its CPU limit of " + std::to_string(std::lround(std::ceil(options.run_cpu_limit_s))) +
              " s (" + describe_status(status) + ")";
      } else if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        why = describe_status(status) + (message.empty() ? "" : ": " + message);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 2) bad_input = true;
      } else if (!is_finished_run(job.run_dir())) {
        why = "the run ended without writing " + (fs::path(job.run_dir()) / run_layout::kSummary).string();
      }
      if (why.empty()) {
        ++result.ran;
        write_run_cost(job, {cpu_seconds(usage), 1024.0 * static_cast<double>(usage.ru_maxrss)});
        progress.finished(job.folder());
      } else {
        failures.emplace_back(job.folder(), why);
        progress.message("run " + job.folder() + " FAILED: " + why);
      }
    };

    // Reaps the workers that have ended, without waiting; true if there were any.
    const auto reap_finished = [&] {
      bool any = false;
      for (std::size_t i = 0; i < running.size();) {
        int status = 0;
        struct rusage usage {};
        if (::wait4(running[i].pid, &status, WNOHANG, &usage) == running[i].pid) {
          reap(running[i], status, usage);
          running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
          any = true;
        } else {
          ++i;
        }
      }
      return any;
    };

    const auto run_loop = [&] {
      for (;;) {
        if (g_stop_signal != 0 && stop_signal == 0) stop_signal = g_stop_signal;
        if (stop_signal != 0) break;
        const bool may_start = failures.empty() || options.keep_going;
        while (running.size() < workers && next < pending.size() && may_start && g_stop_signal == 0) {
          const std::size_t ji = pending[next++];
          const SweepJob& job = jobs[ji];
          if (options.shard && running_elsewhere(job)) {
            // Another shard (an overlapping slicing, a resubmission) runs it: leave it to that one.
            ++result.elsewhere;
            progress.message("run " + job.folder() + " is being run by another process; left to it");
            continue;
          }
          // A reader of the earlier run (render, export, plot: hold_for_reading) finishes first;
          // one that still reads fails this run, not the sweep.
          if (!remove_after_readers(job.run_dir())) {
            const std::string why =
                job.run_dir() + ": being read (a render, export or plot of the earlier run is running)";
            failures.emplace_back(job.folder(), why);
            progress.message("run " + job.folder() + " FAILED: " + why);
            continue;
          }
          fs::create_directories(job.run_dir());
          const ForkedChild child =
              fork_child([&](int msg_fd) { run_child(job, run_job, msg_fd, options.run_cpu_limit_s); }, "sweep worker");
          running.push_back({ji, child.pid, child.msg_fd});
        }
        if (running.empty()) break;

        const bool any = reap_finished();
        progress.tick(running.size());
        if (!any) sleep_ms(20);
      }
    };

    // SIGTERM to every worker, SIGKILL to those still there after the grace time (or at once
    // on a second signal), and wait for all of them.
    const auto stop_workers = [&] {
      stopping = true;
      for (const auto& r : running) ::kill(r.pid, SIGTERM);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.term_grace_s);
      const int count_at_stop = g_signal_count;
      bool killed = false;
      while (!running.empty()) {
        const bool escalate = std::chrono::steady_clock::now() > deadline || g_signal_count != count_at_stop;
        if (escalate && !killed) {
          for (const auto& r : running) ::kill(r.pid, SIGKILL);
          killed = true;
        }
        reap_finished();
        if (!running.empty()) sleep_ms(20);
      }
    };

    try {
      run_loop();
    } catch (...) {
      stop_workers();  // no orphans when the sweep itself fails (fork, pipe, disk)
      throw;
    }

    if (stop_signal != 0) {
      progress.message(std::string("interrupted by ") + (stop_signal == SIGINT ? "SIGINT" : "SIGTERM") + ": stopping " +
                       std::to_string(running.size()) + " running run(s)");
      stop_workers();
    }
  }
  progress.end();

  if (stop_signal != 0) {
    throw SweepInterrupted(stop_signal, std::string("sweep interrupted by ") +
                                            (stop_signal == SIGINT ? "SIGINT" : "SIGTERM") + "; " +
                                            std::to_string(result.skipped + result.ran) + " of " +
                                            std::to_string(result.total) + " runs finished, rerun the sweep to resume");
  }
  if (!failures.empty()) {
    std::string what = std::to_string(failures.size()) + " run(s) of the sweep failed:";
    for (const auto& [name, why] : failures) what += "\n  run " + name + ": " + why;
    if (bad_input) throw InputError(what);
    throw std::runtime_error(what);
  }
  if (!options.shard) {
    result.summary_path = (fs::path(options.dir) / run_layout::kSummary).string();
    write_sweep_summary(result.summary_path, jobs, options.grid.axes, options.reuse_stale);
  }
  return result;
}

std::string collect_sweep(const std::vector<SweepJob>& jobs, const SweepOptions& options) {
  check_layout(jobs, options);
  // Nothing has run into a folder that does not exist: every run is missing, and none is made.
  const bool exists = fs::is_directory(options.dir);
  const std::string lock_path = sweep_lock_path(options.dir);
  if (!exists) {
    std::string what =
        options.dir + ": " + std::to_string(jobs.size()) + " of " + std::to_string(jobs.size()) +
        " runs are not finished (the folder does not exist); run the shards (or the sweep) into it, then collect:";
    for (std::size_t i = 0; i < jobs.size() && i < 20; ++i) what += "\n  " + jobs[i].folder();
    if (jobs.size() > 20) what += "\n  ... and " + std::to_string(jobs.size() - 20) + " more";
    throw SweepIncomplete(what);
  }
  const FolderLock lock = FolderLock::try_acquire(lock_path, false, options.lock_wait_s);
  if (!lock.held()) {
    throw SweepIncomplete(options.dir + ": a sweep or shard is still running in this folder (" + lock_path +
                          " is locked); collect when it has ended");
  }
  // The first 20 missing runs are named, the rest counted.
  constexpr std::size_t kNamed = 20;
  std::vector<std::string> named;
  std::size_t missing = 0;
  std::size_t stale = 0;
  std::size_t reused = 0;
  for (const auto& j : jobs) {
    bool kept_stale = false;
    const std::string why = why_not_kept(j, options, &kept_stale);
    reused += kept_stale ? 1 : 0;
    if (why.empty()) continue;
    ++missing;
    if (why != "unfinished") ++stale;
    if (named.size() < kNamed) named.push_back(why == "unfinished" ? j.folder() : j.folder() + " (" + why + ")");
  }
  if (missing > 0) {
    std::string what =
        options.dir + ": " + std::to_string(missing) + " of " + std::to_string(jobs.size()) + " runs are not finished";
    if (stale) what += " (" + std::to_string(stale) + " of them stale)";
    what += "; run the missing shards (or the sweep) again, then collect:";
    for (const std::string& n : named) what += "\n  " + n;
    if (missing > kNamed) what += "\n  ... and " + std::to_string(missing - kNamed) + " more";
    throw SweepIncomplete(what);
  }
  if (reused > 0) {
    std::fprintf(stderr,
                 "wmsim: warning: --reuse-stale: %zu finished run(s) made by other code than this wmsim's are "
                 "pooled; their numbers are not this code's\n",
                 reused);
  }
  const std::string path = (fs::path(options.dir) / run_layout::kSummary).string();
  write_sweep_summary(path, jobs, options.grid.axes, options.reuse_stale);
  // Only a grid that is complete replaces the folder's definition (a mistyped --collect must not).
  write_definition(options);
  if (!jobs.empty() && jobs.front().scenario_hash != 0) write_sweep_plan(options.dir, jobs);
  return path;
}

SweepStatus sweep_status(const std::string& dir) {
  if (!fs::is_regular_file(fs::path(dir) / kSweepFile)) {
    throw InputError(dir + ": not a sweep folder (no " + std::string(kSweepFile) + ")");
  }
  // The runs of other code are counted here, not refused.
  const SweepIndex index = scan_sweep(dir, true);
  SweepStatus st;
  st.grid = *index.grid;
  st.total = st.grid.runs();
  st.finished = index.runs.size();
  st.in_progress = index.unfinished.size();
  st.started = index.unfinished;
  st.summary = fs::is_regular_file(fs::path(dir) / run_layout::kSummary);
  // Stale: made by another build than this one, or by a plugin file that is not the one at its
  // path now (each file hashed once).
  // Stale: made from another scenario than the latest plan of the grid (a changed --set,
  // --duration or scenario file since: each finished run's scenario.yaml against .sweep.plan), or
  // by another build than this one, or by a plugin file that is not the one at its path now (each
  // file hashed once). One reason per run, the scenario's first.
  const std::vector<SweepJob> all = make_sweep_jobs(dir, st.grid);
  const std::vector<std::uint64_t> plan = read_sweep_plan(dir, all.size());
  st.plan_known = !plan.empty();
  std::map<std::string, std::string> hashes;
  for (std::size_t i = 0; i < all.size(); ++i) {
    SweepJob job = all[i];
    if (!is_finished_run(job.run_dir())) continue;
    std::string why;
    job.scenario_hash = st.plan_known ? plan[i] : 0;
    if (!made_from_scenario(job)) {
      why = "made from another scenario than the latest sweep or submission planned";
    } else {
      try {
        why = stale_code(read_provenance(job.run_dir()), hashes);
      } catch (const InputError& e) {
        why = std::string("its provenance cannot be read (") + e.what() + ")";
      }
    }
    if (why.empty()) continue;
    ++st.stale;
    count_reason(st.stale_reasons, why);
  }
  // Whether someone holds the lock: a shared request fails only against an exclusive holder, an
  // exclusive one against any; asked without waiting and let go at once.
  if (fs::exists(sweep_lock_path(dir))) {
    try {
      st.locked = !FolderLock::try_acquire(sweep_lock_path(dir), false, 0.0).held();
    } catch (const std::exception&) {
      st.lock_known = false;  // a folder we may only read
    }
  }
  return st;
}

}  // namespace wmsim
