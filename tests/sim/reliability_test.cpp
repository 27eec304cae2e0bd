// End-to-end tests of the guarantees the README states: a run folder under its real name is
// whole, one writer per folder, a killed sweep resumes at once, bounded memory, bounded input and
// bounded rendering. Each case reproduces a way a user could once get a result that was not one.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "cli_support.hpp"
#include "base/csv.hpp"
#include "base/files.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::slurp;
using test::wmsim;

pid_t spawn(const std::string& args) { return test::spawn_wmsim(args); }

bool wait_for(const std::function<bool()>& ready, double seconds = 20) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!ready()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

int wait_status(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool alive(pid_t pid) {
  // A zombie counts as gone: it has ended and only waits to be reaped.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

// 1. A reused --out folder: an interrupted run leaves neither its own nor the earlier run.
TEST(Reliability, InterruptedRunIntoAnEarlierRunsFolderLeavesNothingThatLooksFinished) {
  const auto d = fresh_dir("reuse") / "D";
  ASSERT_EQ(wmsim("run --duration 10 --seed 1 --out " + d.string()).status, 0);
  ASSERT_TRUE(fs::exists(d / "summary.csv"));
  const pid_t pid = spawn("run --duration 3600 --seed 5 --out " + d.string());
  ASSERT_TRUE(wait_for([&] { return fs::exists(fs::path(d.string() + ".partial") / "truth.csv.partial"); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_status(pid), 130);
  EXPECT_FALSE(fs::exists(d)) << "the seed-1 run, or a mix of both, is still there";
  const auto r = wmsim("render " + d.string() + " --out " + (d.parent_path() / "x.mp4").string() + " --to 1");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(fs::exists(d.parent_path() / "x.mp4"));
}

TEST(Reliability, AFailedRunLeavesNoEarlierRunBehind) {
  // A write that fails part-way (here: a file-size limit, as a full disk would) ends the run with
  // exit 1; the folder holds neither the earlier run nor a part of the new one.
  const auto d = fresh_dir("diskfull") / "D";
  ASSERT_EQ(wmsim("run --duration 10 --seed 1 --out " + d.string()).status, 0);
  const std::string cmd = "sh -c 'trap \"\" XFSZ; ulimit -f 200; exec " + std::string(WMSIM_EXE) +
                          " run --duration 60 --seed 5 --out " + d.string() + "' </dev/null >/dev/null 2>" +
                          (d.parent_path() / "err").string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1) << slurp(d.parent_path() / "err");
  EXPECT_NE(slurp(d.parent_path() / "err").find("wmsim: error:"), std::string::npos);
  EXPECT_FALSE(fs::exists(d));
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));
}

TEST(Reliability, ALowerRecordLevelKeepsNoFileOfTheEarlierRun) {
  const auto d = fresh_dir("lower") / "D";
  ASSERT_EQ(wmsim("run --duration 2 --record full --out " + d.string()).status, 0);
  ASSERT_TRUE(fs::exists(d / "truth.csv"));
  ASSERT_EQ(wmsim("run --duration 2 --record summary --seed 3 --out " + d.string()).status, 0);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"scenario.yaml", "provenance.yaml", "summary.csv", "errors.sketch",
                                          "consistency.csv", "nees.csv"}));
  EXPECT_NE(slurp(d / "scenario.yaml").find("seed: 3"), std::string::npos);
}

TEST(Reliability, AFolderHoldingOtherFilesIsNeverReplaced) {
  const auto d = fresh_dir("foreign");
  std::ofstream(d / "notes.txt") << "mine";
  const auto r = wmsim("run --duration 1 --out " + d.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("holds notes.txt, which is not a file of a run"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));
}

// 2. Two runs into one folder at once: the second is refused, as a second sweep is.
TEST(Reliability, ASecondRunIntoABusyFolderIsRefused) {
  const auto d = fresh_dir("busy") / "D";
  const pid_t first = spawn("run --duration 3600 --seed 1 --out " + d.string());
  ASSERT_TRUE(wait_for([&] { return fs::exists(fs::path(d.string() + ".partial") / "scenario.yaml"); }));
  const auto second = wmsim("run --duration 30 --seed 2 --out " + d.string());
  EXPECT_EQ(second.status, 1) << "a busy folder is no bad input";
  EXPECT_NE(
      second.err.find(d.string() + ": another run is running in this folder (" + d.string() + ".partial is locked)"),
      std::string::npos)
      << second.err;
  kill(first, SIGINT);
  EXPECT_EQ(wait_status(first), 130);
  EXPECT_FALSE(fs::exists(d));
}

// A second run that waited for the first to finish and replaced its result says so; it never
// replaces it silently. (Which of the two happens depends on the machine's speed.)
TEST(Reliability, ARunThatWaitedForAnotherAndReplacedItSaysSo) {
  const auto d = fresh_dir("waited") / "D";
  const pid_t first = spawn("run --duration 120 --record summary --seed 1 --out " + d.string());
  ASSERT_TRUE(wait_for([&] { return fs::exists(fs::path(d.string() + ".partial") / "scenario.yaml"); }));
  const auto second = wmsim("run --duration 1 --record summary --seed 2 --out " + d.string());
  const int first_status = wait_status(first);
  if (second.status == 0) {
    EXPECT_EQ(first_status, 0);
    EXPECT_NE(second.err.find(d.string() + ": waited "), std::string::npos) << second.err;
    EXPECT_NE(second.err.find(" s for another run writing it to finish; its result is replaced by this run"),
              std::string::npos)
        << second.err;
    EXPECT_NE(slurp(d / "scenario.yaml").find("seed: 2"), std::string::npos);
  } else {
    EXPECT_EQ(second.status, 1) << second.err;
    EXPECT_NE(second.err.find("another run is running in this folder"), std::string::npos) << second.err;
  }
}

// A sweep whose run's folder another process holds fails that run (exit 1: not bad input).
TEST(Reliability, ASweepWhoseRunFolderIsBusyExitsOne) {
  const auto d = fresh_dir("sweep_busy");
  const fs::path run = d / "s" / "runs" / "O-good-1";
  const pid_t holder = spawn("run --duration 3600 --record summary --out " + run.string());
  ASSERT_TRUE(wait_for([&] { return fs::exists(fs::path(run.string() + ".partial") / "scenario.yaml"); }));
  const auto r =
      wmsim("sweep --variants O --networks good --seeds 1 --duration 1 --jobs 1 --out " + (d / "s").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("run O-good-1: exit status 1: " + run.string() + ": another run is running in this folder"),
            std::string::npos)
      << r.err;
  kill(holder, SIGINT);
  EXPECT_EQ(wait_status(holder), 130);
}

// Readers and writers of one run folder. A reader (render, export, plot) holds the folder shared;
// a writer replacing it takes it exclusively first. Here the test process plays the other side.
TEST(Reliability, ReadersOfARunSeeItWholeOrRefuse) {
  const auto d = fresh_dir("readers");
  const fs::path run = d / "run";
  ASSERT_EQ(wmsim("run --duration 2 --record full --out " + run.string()).status, 0);
  ASSERT_EQ(wmsim("export " + run.string() + " --mcap " + (d / "clean.mcap").string()).status, 0);
  const std::string summary = slurp(run / "summary.csv");
  {
    // A reader holds the run: a new run into its folder waits, then is refused, and the run stays.
    const FolderLock reader = FolderLock::try_acquire(run.string(), true, 0.0, true);
    ASSERT_TRUE(reader.held());
    const auto r = wmsim("run --duration 1 --seed 5 --out " + run.string());
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(run.string() + ": being read (a render, export or plot of the earlier run is running)"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(slurp(run / "summary.csv"), summary);
  }
  {
    // A writer is replacing the run: readers refuse instead of reading half of it.
    const FolderLock writer = FolderLock::try_acquire(run.string(), true, 0.0);
    ASSERT_TRUE(writer.held());
    for (const std::string& cmd : {"export " + run.string() + " --mcap " + (d / "x.mcap").string(),
                                   "render " + run.string() + " --frames " + (d / "frames").string() + " --to 0.1",
                                   "plot " + run.string() + " --over-time"}) {
      const auto r = wmsim(cmd);
      EXPECT_EQ(r.status, 1) << cmd << "\n" << r.err;
      EXPECT_NE(r.err.find(run.string() + ": being replaced by a new run"), std::string::npos) << cmd << "\n" << r.err;
    }
    EXPECT_FALSE(fs::exists(d / "x.mcap"));
  }
  // Two exports to one file at once: each writes its own temporary file, and the file is whole.
  const pid_t a = spawn("export " + run.string() + " --mcap " + (d / "two.mcap").string());
  const pid_t b = spawn("export " + run.string() + " --mcap " + (d / "two.mcap").string());
  EXPECT_EQ(wait_status(a), 0);
  EXPECT_EQ(wait_status(b), 0);
  EXPECT_EQ(slurp(d / "two.mcap"), slurp(d / "clean.mcap"));
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
  // A folder missing a file its record level promises is not a whole run.
  fs::remove(run / "estimates.csv");
  for (const std::string& cmd : {"export " + run.string() + " --mcap " + (d / "y.mcap").string(),
                                 "render " + run.string() + " --frames " + (d / "frames2").string() + " --to 0.1"}) {
    const auto r = wmsim(cmd);
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_NE(r.err.find((run / "estimates.csv").string() + ": missing, though the run has truth.csv"),
              std::string::npos)
        << cmd << "\n"
        << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "y.mcap"));
}

// A sweep running a run again waits for a reader of the earlier one, and fails that run (not the
// others) while it still reads.
TEST(Reliability, ASweepDoesNotClearARunBeingRead) {
  const auto d = fresh_dir("sweep_reader");
  const std::string sweep =
      "sweep --variants O --networks good --seeds 2 --duration 1 --jobs 1 --out " + (d / "s").string();
  ASSERT_EQ(wmsim(sweep).status, 0);
  const fs::path run = d / "s" / "runs" / "O-good-1";
  fs::remove(run / "summary.csv");  // unfinished now: the sweep runs it again
  {
    const FolderLock reader = FolderLock::try_acquire(run.string(), true, 0.0, true);
    ASSERT_TRUE(reader.held());
    const auto r = wmsim(sweep);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("run O-good-1: " + run.string() + ": being read"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(run / "scenario.yaml")) << "the folder being read is left as it was";
  }
  const auto again = wmsim(sweep);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(fs::exists(run / "summary.csv"));
}

// An interrupted export leaves no temporary file behind.
TEST(Reliability, AnInterruptedExportLeavesNothing) {
  const auto d = fresh_dir("export_sigint");
  ASSERT_EQ(wmsim("run --duration 300 --record full --out " + (d / "run").string()).status, 0);
  const pid_t pid = spawn("export " + (d / "run").string() + " --mcap " + (d / "out.mcap").string());
  const bool started = wait_for([&] {
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().rfind("out.mcap.partial", 0) == 0) return true;
    return false;
  });
  kill(pid, SIGINT);
  const int status = wait_status(pid);
  if (started) {
    EXPECT_TRUE(status == 130 || status == 0) << status;  // 0: it had just finished
  }
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
  if (status == 130) {
    EXPECT_FALSE(fs::exists(d / "out.mcap"));
  }
}

// An interrupted run's standard output, a file or a pipe, still says what the run was.
TEST(Reliability, AnInterruptedRunsOutputSaysWhatItWas) {
  const auto d = fresh_dir("interrupted_stdout");
  const fs::path out = d / "stdout.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = std::string("exec ") + WMSIM_EXE + " run --duration 3600 --record summary --seed 3 --out " +
                            (d / "run").string() + " >" + out.string() + " 2>/dev/null </dev/null";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_TRUE(wait_for([&] { return fs::exists(fs::path((d / "run").string() + ".partial") / "scenario.yaml"); }));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_status(pid), 130);
  EXPECT_NE(slurp(out).find("wmsim run: variant T, network good, seed 3, 3600 s to simulate into " +
                            (d / "run").string() + "/ (record level summary)\n"),
            std::string::npos)
      << slurp(out);
}

// 3. A scenario that needs more memory than the machine is refused up front, naming the keys.
std::string team_scenario(int n) {
  std::ostringstream s;
  s << "robots:\n  team:\n";
  for (int i = 0; i < n; ++i) {
    s << "    - {name: r" << i << ", start: [" << -4.0 + 0.9 * (i % 9) << ", " << -2.5 + 0.7 * (i / 9) << ", 0]}\n";
  }
  s << "ball:\n  start: [4.3, 2.8]\n";
  return s.str();
}

TEST(Reliability, AScenarioTooLargeForMemoryIsRefusedNamingTheKeys) {
  const auto d = fresh_dir("memory");
  std::ofstream(d / "robots-64.yaml") << team_scenario(64);
  const auto r = wmsim("run " + (d / "robots-64.yaml").string() +
                       " --set estimators.teammate_pf.particles=100000 --duration 2 --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("estimators.teammate_pf.particles"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_FALSE(fs::exists(d / "out.partial"));
  // The same limit applies to validate and sweep, and --max-memory moves it.
  EXPECT_EQ(wmsim("validate --max-memory 1M").status, 2);
  EXPECT_EQ(wmsim("validate --max-memory 1G").status, 0);
  const auto s =
      wmsim("sweep --variants T --networks good --seeds 1 --duration 1 --max-memory 1M --out " + (d / "s").string());
  EXPECT_EQ(s.status, 2) << s.err;
  EXPECT_FALSE(fs::exists(d / "s" / "runs"));
}

// A run whose estimated CPU time is past the limit is refused up front, naming the keys, as
// one too large for memory is; --max-hours moves the limit.
TEST(Reliability, ARunTooLongIsRefusedNamingTheKeys) {
  const auto d = fresh_dir("too_long");
  const auto r = wmsim("run --duration 1e6 --set physics_step=1e-5 --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the run would take about "), std::string::npos) << r.err;
  EXPECT_NE(
      r.err.find("hours of CPU, more than the limit of 24 hours (duration 1e+06 s at period 0.03 s and physics_step "
                 "1e-05 s, 3 robots)"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--max-hours H"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_EQ(wmsim("validate --duration 1e6 --set physics_step=1e-5 --max-hours 1000").status, 0);
  EXPECT_EQ(wmsim("validate --duration 180 --max-hours 0.000001").status, 2);
  const auto s = wmsim("sweep --variants T --networks good --seeds 1 --duration 1e6 --set physics_step=1e-5 --out " +
                       (d / "s").string());
  EXPECT_EQ(s.status, 2) << s.err;
  // The opponents' error samples count in the memory estimate: a match needs more than the
  // thesis world at the same team size.
  const auto match = wmsim("validate " + std::string(WMSIM_SOURCE_DIR) +
                           "/scenarios/match.yaml --duration 100000 --max-hours 100 --max-memory 200M");
  const auto thesis = wmsim("validate --duration 100000 --max-hours 100 --max-memory 200M");
  EXPECT_EQ(match.status, 2) << match.err;
  EXPECT_NE(match.err.find("the opponents' error samples"), std::string::npos) << match.err;
  EXPECT_EQ(thesis.status, 2);
  EXPECT_EQ(thesis.err.find("the opponents' error samples"), std::string::npos) << thesis.err;
}

TEST(Reliability, SixtyFourRobotsRun) {
  const auto d = fresh_dir("robots64");
  std::ofstream(d / "robots-64.yaml") << team_scenario(64);
  const auto r = wmsim("run " + (d / "robots-64.yaml").string() + " --duration 0.3 --record summary --out " +
                       (d / "out").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "out" / "summary.csv"));
}

// 4. Scenario files that are not regular files are refused at once, with no unbounded read.
TEST(Reliability, DevicesAndFifosAreRefusedAndStandardInputIsRead) {
  const auto d = fresh_dir("devices");
  const auto zero = wmsim("validate /dev/zero");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("/dev/zero: is a character device, not a scenario file"), std::string::npos) << zero.err;
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  // `timeout` guards the test against the hang it checks for.
  const auto fifo = wmsim("validate " + (d / "fifo").string());
  EXPECT_EQ(fifo.status, 2);
  EXPECT_NE(fifo.err.find("is a FIFO (named pipe), not a scenario file"), std::string::npos) << fifo.err;
  std::ofstream(d / "s.yaml") << "duration: 7\n";
  const std::string cmd = std::string("timeout 20 ") + WMSIM_EXE + " validate - < " + (d / "s.yaml").string() + " > " +
                          (d / "out").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0) << slurp(d / "out");
  EXPECT_NE(slurp(d / "out").find("duration: 7"), std::string::npos);
  // An endless stream on standard input stops at the cap.
  const std::string endless =
      std::string("timeout 20 ") + WMSIM_EXE + " validate - < /dev/zero > " + (d / "out2").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(endless.c_str())), 2);
  EXPECT_NE(slurp(d / "out2").find("standard input: too large"), std::string::npos) << slurp(d / "out2");
}

// 5. A SIGKILLed sweep's workers die with it, and the sweep resumes at once.
std::vector<pid_t> children_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t c; in >> c;) out.push_back(c);
  return out;
}

TEST(Reliability, AKilledSweepsWorkersDieWithItAndTheSweepResumesAtOnce) {
  const auto d = fresh_dir("sweepkill") / "S";
  const std::string args = "sweep --variants T --networks good --seeds 2 --duration 300 --jobs 2 --out " + d.string();
  const pid_t sweep = spawn(args);
  ASSERT_TRUE(wait_for([&] { return children_of(sweep).size() == 2; }));
  const std::vector<pid_t> workers = children_of(sweep);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(sweep, SIGKILL);
  EXPECT_EQ(wait_status(sweep), 128 + SIGKILL);
  for (pid_t w : workers)
    EXPECT_TRUE(wait_for([&] { return !alive(w); }, 5)) << "worker " << w << " outlived the sweep";
  const auto again = wmsim(args);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(fs::exists(d / "summary.csv"));
}

// 6. Rendering is bounded, and says up front how many frames it writes.
TEST(Reliability, RenderIsBoundedAndCountsItsFramesFirst) {
  const auto d = fresh_dir("render_bound");
  ASSERT_EQ(wmsim("run --duration 2 --record errors --out " + (d / "run").string()).status, 0);
  const auto slow = wmsim("render " + (d / "run").string() + " --out " + (d / "v.mp4").string() + " --speed 1e-6");
  EXPECT_EQ(slow.status, 2);
  EXPECT_NE(slow.err.find("more than the limit of 100000; raise --speed, narrow --from/--to, or raise --max-frames"),
            std::string::npos)
      << slow.err;
  EXPECT_FALSE(fs::exists(d / "v.mp4"));
  const auto ok =
      wmsim("render " + (d / "run").string() + " --frames " + (d / "f").string() + " --size 64x36 --fps 5 --to 1");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("wmsim render: 6 frames (1.2 s of video)"), std::string::npos) << ok.out;
  const auto capped = wmsim("render " + (d / "run").string() + " --frames " + (d / "g").string() +
                            " --size 64x36 --fps 5 --to 1 --max-frames 5");
  EXPECT_EQ(capped.status, 2);
}

// 7. Smaller ones.
TEST(Reliability, TeleportsNeverMergeBodies) {
  const auto d = fresh_dir("teleport");
  std::ofstream(d / "s.yaml") << "duration: 6\nevents:\n"
                                 "  - {t: 1, kind: teleport, object: alpha, to: [0, 0, 0]}\n"
                                 "  - {t: 1, kind: teleport, object: beta, to: [0, 0, 1]}\n"
                                 "  - {t: 1, kind: teleport, object: ball, to: [0, 0, 0]}\n";
  ASSERT_EQ(wmsim("run " + (d / "s.yaml").string() + " --record errors --out " + (d / "run").string()).status, 0);
  const CsvTable t = CsvTable::read((d / "run" / "truth.csv").string(), {"t", "object", "x", "y"});
  std::map<std::pair<long, std::string>, std::pair<double, double>> at;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    at[{std::lround(t.number(r, 0) * 100), std::string(t.text(r, 1))}] = {t.number(r, 2), t.number(r, 3)};
  }
  const auto dist = [&](long tc, const std::string& a, const std::string& b) {
    const auto p = at.at({tc, a}), q = at.at({tc, b});
    return std::hypot(p.first - q.first, p.second - q.second);
  };
  // Just after the teleport every pair of bodies is apart (robot radius 0.25 m, ball 0.1 m)...
  EXPECT_GE(dist(102, "alpha", "beta"), 0.5);
  EXPECT_GE(dist(102, "alpha", "ball"), 0.35);
  EXPECT_GE(dist(102, "beta", "ball"), 0.35);
  // ... and both robots drive on afterwards.
  EXPECT_GT(dist(102, "alpha", "alpha") + std::hypot(at.at({102, "alpha"}).first - at.at({501, "alpha"}).first,
                                                     at.at({102, "alpha"}).second - at.at({501, "alpha"}).second),
            0.3);
  EXPECT_GT(std::hypot(at.at({102, "beta"}).first - at.at({501, "beta"}).first,
                       at.at({102, "beta"}).second - at.at({501, "beta"}).second),
            0.3);
}

TEST(Reliability, SweepIntoAFileIsBadInput) {
  const auto d = fresh_dir("sweep_file");
  std::ofstream(d / "file") << "x";
  const auto r = wmsim("sweep --variants T --networks good --seeds 1 --duration 1 --out " + (d / "file").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out " + (d / "file").string() + ": exists and is not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d / "file"), "x");
}

TEST(Reliability, RenderOptionsNameTheirRealLimits) {
  const auto d = fresh_dir("render_limits");
  ASSERT_EQ(wmsim("run --duration 1 --record errors --out " + (d / "run").string()).status, 0);
  const auto big = wmsim("render " + (d / "run").string() + " --out " + (d / "x.mp4").string() + " --size 8000x100");
  EXPECT_EQ(big.status, 2);
  EXPECT_NE(big.err.find("expected a whole number from 16 to 7680"), std::string::npos) << big.err;
  const auto tall = wmsim("render " + (d / "run").string() + " --out " + (d / "x.mp4").string() + " --size 100x5000");
  EXPECT_NE(tall.err.find("from 16 to 4320"), std::string::npos) << tall.err;
  const auto avi = wmsim("render " + (d / "run").string() + " --out " + (d / "x.avi").string());
  EXPECT_EQ(avi.status, 2);
  EXPECT_NE(avi.err.find("name it FILE.mp4"), std::string::npos) << avi.err;
  EXPECT_FALSE(fs::exists(d / "x.avi"));
  const auto quality = wmsim("render " + (d / "run").string() + " --out " + (d / "x.mp4").string() + " --quality best");
  EXPECT_EQ(quality.status, 2);
  EXPECT_NE(quality.err.find("--quality best: allowed: small, fast"), std::string::npos) << quality.err;
  EXPECT_FALSE(fs::exists(d / "x.mp4"));
}

TEST(Reliability, RecordingsWhoseTimesAreNotTheRunsPeriodsAreRefused) {
  const auto d = fresh_dir("render_times");
  ASSERT_EQ(wmsim("run --duration 1 --record errors --out " + (d / "run").string()).status, 0);
  std::ofstream(d / "run" / "truth.csv", std::ios::app) << "1e308,alpha,0,0,0,0,0,0\n";
  const auto r = wmsim("render " + (d / "run").string() + " --out " + (d / "x.mp4").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not one of the run's periods"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "x.mp4"));
}

}  // namespace
}  // namespace wmsim
