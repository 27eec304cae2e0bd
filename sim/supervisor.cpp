#include "sim/supervisor.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <stdexcept>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "base/process.hpp"
#include "sim/plugins.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxSites = 512;
constexpr int kMaxRows = 32;

struct Site {
  char plugin[256];
  char what[128];
  char robot[96];
};

struct SummaryCell {
  int kind = 0, quantity = 0;
  Summary summary;
  std::size_t report_times = 0;
};

// Shared by the supervised process (which writes) and its supervisor (which reads). Its atomics
// are lock-free, so they work across processes.
struct Shared {
  std::atomic<unsigned> seq{0};  ///< incremented at every call start
  std::atomic<int> in_call{0};
  std::atomic<int> site{-1};
  std::atomic<long long> sim_t_ns{0};
  std::atomic<long long> started_ns{0};  ///< CLOCK_MONOTONIC
  char call[64] = {};
  std::atomic<int> n_sites{0};
  Site sites[kMaxSites];
  // The result, written before `finished`.
  long long periods = 0, physics_steps = 0;
  int n_rows = 0;
  SummaryCell rows[kMaxRows];
  std::atomic<int> finished{0};
};
static_assert(std::atomic<long long>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

Shared* g_shared = nullptr;  // set in the supervised process only

long long monotonic_ns() {
  struct timespec ts {};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void copy_text(char* dst, std::size_t n, const std::string& s) {
  const std::size_t k = std::min(n - 1, s.size());
  std::memcpy(dst, s.data(), k);
  dst[k] = '\0';
}

volatile sig_atomic_t g_child_stop = 0;
extern "C" void on_child_stop(int) { g_child_stop = 1; }
bool child_should_stop() { return g_child_stop != 0; }

void sleep_ms(int ms) {
  struct timespec ts {
    0, static_cast<long>(ms) * 1000000L
  };
  ::nanosleep(&ts, nullptr);
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGKILL:
      return "SIGKILL";
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    default:
      return "signal " + std::to_string(sig);
  }
}

std::string seconds_text(long long t_ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", to_seconds(t_ns));
  return b;
}

// What the supervised process was doing, as the supervisor last saw it.
struct Snapshot {
  bool in_call = false;
  Site site{};
  std::string call;
  long long sim_t_ns = 0;
};

Snapshot snapshot(const Shared& s) {
  Snapshot out;
  out.in_call = s.in_call.load(std::memory_order_acquire) != 0;
  const int i = s.site.load(std::memory_order_relaxed);
  if (out.in_call && i >= 0 && i < kMaxSites) out.site = s.sites[i];
  out.call.assign(s.call, strnlen(s.call, sizeof s.call));
  out.sim_t_ns = s.sim_t_ns.load(std::memory_order_relaxed);
  return out;
}

// "plugin P: variant V, robot R, t = 1.020 s, CALL"
std::string where(const Snapshot& s) {
  return "plugin " + std::string(s.site.plugin) + ": " + s.site.what + ", robot " + s.site.robot +
         ", t = " + seconds_text(s.sim_t_ns) + " s, " + s.call;
}

// "in CALL of variant V, robot R, at t = 1.020 s"
std::string in_call(const Snapshot& s) {
  return "in " + s.call + " of " + s.site.what + ", robot " + s.site.robot + ", at t = " + seconds_text(s.sim_t_ns) +
         " s";
}

// Removes what the dead child left of the run: its staging folder, when nobody else holds it.
void remove_partial(const std::string& out_dir) {
  const std::string partial = out_dir + ".partial";
  std::error_code ec;
  if (!fs::is_directory(partial, ec)) return;
  FolderLock lock = FolderLock::try_acquire(partial, true, 0.0);
  if (!lock.held()) return;  // another live run's
  lock.release();
  fs::remove_all(partial, ec);
}

// The child's status and message: 0 ok, 1 error, 2 bad input, 3 interrupted, 4 plugin error.
enum ChildStatus { kOk = 0, kError = 1, kBadInput = 2, kInterrupted = 3, kPluginError = 4 };

[[noreturn]] void child_main(Shared* shared, int msg_fd, const Scenario& scenario, const RunConfig& config,
                             RunResult (*run)(const Scenario&, const RunConfig&)) {
  // The supervisor passes SIGINT and SIGTERM on: the run stops cleanly between two periods.
  struct sigaction sa {};
  sa.sa_handler = on_child_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  g_shared = shared;
  RunConfig c = config;
  c.should_stop = child_should_stop;
  int status = kError;
  std::string message;
  try {
    const RunResult r = run(scenario, c);
    shared->periods = r.periods;
    shared->physics_steps = r.physics_steps;
    shared->n_rows = static_cast<int>(std::min<std::size_t>(r.summary.size(), kMaxRows));
    for (int i = 0; i < shared->n_rows; ++i) {
      const SummaryRow& row = r.summary[static_cast<std::size_t>(i)];
      shared->rows[i] = {static_cast<int>(row.kind), static_cast<int>(row.quantity), row.summary, row.report_times};
    }
    shared->finished.store(1, std::memory_order_release);
    status = kOk;
  } catch (const RunInterrupted& e) {
    status = kInterrupted;
    message = e.what();
  } catch (const InputError& e) {
    status = kBadInput;
    message = e.what();
  } catch (const PluginError& e) {
    status = kPluginError;
    message = e.what();
  } catch (const std::exception& e) {
    status = kError;
    message = e.what();
  } catch (...) {
    status = kError;
    message = "unknown exception";
  }
  write_message(msg_fd, message);
  std::fflush(nullptr);
  ::_exit(status);
}

}  // namespace

bool run_uses_plugin(const Scenario& scenario) { return !plugins_used(scenario).empty(); }

int watch_site(const std::string& plugin, const std::string& what, const std::string& robot) {
  if (!g_shared) return -1;
  const int i = g_shared->n_sites.load(std::memory_order_relaxed);
  if (i >= kMaxSites) return -1;
  Site& s = g_shared->sites[i];
  copy_text(s.plugin, sizeof s.plugin, plugin);
  copy_text(s.what, sizeof s.what, what);
  copy_text(s.robot, sizeof s.robot, robot);
  g_shared->n_sites.store(i + 1, std::memory_order_release);
  return i;
}

WatchedCall::WatchedCall(int site, const char* call, TimeNs t) {
  Shared* s = g_shared;
  if (!s || site < 0 || s->in_call.load(std::memory_order_relaxed) != 0) return;  // not watched, or nested
  s->site.store(site, std::memory_order_relaxed);
  std::strncpy(s->call, call, sizeof s->call - 1);
  s->sim_t_ns.store(t, std::memory_order_relaxed);
  s->started_ns.store(monotonic_ns(), std::memory_order_relaxed);
  s->seq.fetch_add(1, std::memory_order_relaxed);
  s->in_call.store(1, std::memory_order_release);
  active_ = true;
}

WatchedCall::~WatchedCall() {
  if (active_) g_shared->in_call.store(0, std::memory_order_release);
}

RunResult run_supervised(const Scenario& scenario, const RunConfig& config,
                         RunResult (*run)(const Scenario&, const RunConfig&)) {
  void* mem = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) throw std::runtime_error(std::string("supervised run: mmap: ") + std::strerror(errno));
  struct Unmap {
    void* p;
    ~Unmap() { ::munmap(p, sizeof(Shared)); }
  } unmap{mem};
  Shared* shared = new (mem) Shared();
  const ForkedChild child =
      fork_child([&](int msg_fd) { child_main(shared, msg_fd, scenario, config, run); }, "supervised run");
  const pid_t pid = child.pid;

  const long long budget_ns = static_cast<long long>(config.plugin_call_budget_s * 1e9);
  constexpr long long kStopGraceNs = 1000000000LL;  // a child told to stop that has not within this is killed
  std::string message;
  int status = 0;
  bool timed_out = false, stop_forwarded = false, stop_killed = false;
  long long forwarded_at = 0;
  Snapshot seen;
  unsigned overdue_seq = 0;
  bool overdue = false;
  for (;;) {
    read_messages(child.msg_fd, message);
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    const long long now = monotonic_ns();
    if (!stop_forwarded && config.should_stop && config.should_stop()) {
      ::kill(pid, SIGTERM);
      stop_forwarded = true;
      forwarded_at = now;
    }
    if (stop_forwarded && !stop_killed && now - forwarded_at > kStopGraceNs) {
      seen = snapshot(*shared);
      ::kill(pid, SIGKILL);
      stop_killed = true;
    }
    // A call past its budget: killed once two looks agree that it is the same call.
    if (!timed_out && shared->in_call.load(std::memory_order_acquire) != 0 &&
        now - shared->started_ns.load(std::memory_order_relaxed) > budget_ns) {
      const unsigned seq = shared->seq.load(std::memory_order_relaxed);
      if (overdue && seq == overdue_seq && shared->in_call.load(std::memory_order_acquire) != 0) {
        seen = snapshot(*shared);
        ::kill(pid, SIGKILL);
        timed_out = true;
      } else {
        overdue = true;
        overdue_seq = seq;
      }
    } else if (!timed_out) {
      overdue = false;
    }
    sleep_ms(2);
  }
  read_messages(child.msg_fd, message);
  ::close(child.msg_fd);
  const bool finished = shared->finished.load(std::memory_order_acquire) != 0;
  if (!timed_out && !stop_killed) seen = snapshot(*shared);

  const bool exited = WIFEXITED(status);
  const int code = exited ? WEXITSTATUS(status) : -1;
  if (exited && code == kOk && finished) {
    RunResult r;
    r.periods = shared->periods;
    r.physics_steps = shared->physics_steps;
    for (int i = 0; i < shared->n_rows; ++i) {
      const SummaryCell& c = shared->rows[i];
      r.summary.push_back({scenario.estimators.variant,
                           std::string(enum_name(scenario.network.condition)),
                           static_cast<TargetKind>(c.kind),
                           static_cast<Quantity>(c.quantity),
                           c.summary,
                           c.report_times,
                           {},
                           {}});
    }
    return r;
  }
  // The child's own report of a failure: its folder is cleaned up already.
  if (exited && !message.empty() && !timed_out && !stop_killed) {
    if (code == kBadInput) throw InputError(message);
    if (code == kInterrupted) throw RunInterrupted(message);
    if (code == kPluginError) throw PluginError(message);
    throw std::runtime_error(message);
  }
  remove_partial(config.out_dir);
  const std::string removed = "; the unfinished run was removed, " + config.out_dir + " was not written";
  if (timed_out) {
    char b[96];
    std::snprintf(b, sizeof b, ": did not return within the budget of %g s (--plugin-budget)",
                  config.plugin_call_budget_s);
    throw PluginError(where(seen) + b + "; it was stopped" + removed);
  }
  if (stop_forwarded) {
    std::string what = "interrupted at t = " + seconds_text(seen.sim_t_ns) + " s";
    if (stop_killed && seen.in_call)
      what += ", killed in a call of plugin " + std::string(seen.site.plugin) + " (" + in_call(seen) + ")";
    throw RunInterrupted(what + removed);
  }
  if (!exited) {
    const std::string sig = signal_name(WTERMSIG(status));
    if (seen.in_call)
      throw PluginError("plugin " + std::string(seen.site.plugin) + " crashed (" + sig + ") " + in_call(seen) +
                        removed);
    throw std::runtime_error("the run's process crashed (" + sig +
                             ") outside any plugin call, at t = " + seconds_text(seen.sim_t_ns) + " s" + removed);
  }
  // Exited without finishing and without a word: a plugin's exit() or os._exit(), or a sanitizer.
  if (seen.in_call) {
    throw PluginError("plugin " + std::string(seen.site.plugin) + " ended the run's process (exit status " +
                      std::to_string(code) + ") " + in_call(seen) + ", before the run finished" + removed);
  }
  throw std::runtime_error("the run's process ended (exit status " + std::to_string(code) +
                           ") before the run finished" + removed);
}

}  // namespace wmsim
