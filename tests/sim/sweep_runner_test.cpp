// The sweep runner: worker processes, resuming, failures, the lock, signals and progress.
#include "sim/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <fstream>
#include <set>
#include <thread>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "base/rng.hpp"
#include "tests/study/fake_run.hpp"

namespace wmsim {
namespace {

namespace fs = std::filesystem;
using testing::fake_run;
using testing::fresh_dir;
using testing::slurp;

const std::vector<std::string> kVariants = {"S", "R", "P"};  // given out of order on purpose
const std::vector<std::string> kNetworks = {"bad", "good"};
const std::vector<std::uint64_t> kSeeds = {2, 1, 3};

SweepOptions quiet(const fs::path& dir, unsigned jobs) {
  SweepOptions o;
  o.dir = dir.string();
  o.jobs = jobs;
  o.progress = ProgressStyle::none;
  return o;
}

int fake_job(const SweepJob& job) {
  fake_run(job, 40);
  return 0;
}

// The uninterrupted sweep, run once with one worker: the reference output.
const std::string& reference_summary() {
  static const std::string summary = [] {
    // Per process: ctest runs the cases that need it in parallel.
    const auto dir = fresh_dir("sweep_reference_" + std::to_string(::getpid()));
    const auto jobs = make_sweep_jobs(dir.string(), kVariants, kNetworks, kSeeds);
    run_sweep(jobs, quiet(dir, 1), fake_job);
    std::string text = slurp(dir / "summary.csv");
    fs::remove_all(dir);
    return text;
  }();
  return summary;
}

int count_finished(const fs::path& dir) {
  int n = 0;
  if (!fs::exists(dir / "runs")) return 0;
  for (const auto& e : fs::directory_iterator(dir / "runs")) n += fs::exists(e.path() / "summary.csv");
  return n;
}

TEST(Sweep, SummaryIsByteIdenticalWithOneAndTwoWorkers) {
  const std::string& ref = reference_summary();
  const auto dir = fresh_dir("sweep_two");
  const auto jobs = make_sweep_jobs(dir.string(), kVariants, kNetworks, kSeeds);
  const SweepResult r = run_sweep(jobs, quiet(dir, 2), fake_job);
  EXPECT_EQ(r.total, 18u);
  EXPECT_EQ(r.ran, 18u);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_EQ(slurp(dir / "summary.csv"), ref);
  // 3 variants x 2 networks x 6 statistics, in canonical order.
  const auto rows = read_summary_csv((dir / "summary.csv").string());
  ASSERT_EQ(rows.size(), 36u);
  EXPECT_EQ(rows[0].variant, "P");
  EXPECT_EQ(rows[0].network, "good");
  EXPECT_EQ(rows[6].network, "bad");
  EXPECT_EQ(rows[35].variant, "S");
  // Pooled over the 3 seeds: 40 ticks x 3 observers x 3 seeds self samples.
  EXPECT_EQ(rows[0].summary.n, 360u);
  EXPECT_EQ(rows[2].summary.n, 720u);
}

TEST(Sweep, PooledRowsAreTheSummariesOfTheConcatenatedSamples) {
  const auto dir = fresh_dir("sweep_pool");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2});
  run_sweep(jobs, quiet(dir, 2), fake_job);
  ErrorSamples all = read_error_samples(jobs[0].run_dir() + "/errors.bin");
  all.append(read_error_samples(jobs[1].run_dir() + "/errors.bin"));
  const auto rows = read_summary_csv((dir / "summary.csv").string());
  for (std::size_t i = 0; i < kNumStatistics; ++i) {
    const Summary s = summarize(std::span<const float>(all.series[i]));
    EXPECT_EQ(rows[i].summary.n, s.n);
    EXPECT_NEAR(rows[i].summary.median, s.median, 5e-7);
    EXPECT_NEAR(rows[i].summary.mean, s.mean, 5e-7);
  }
}

TEST(Sweep, FinishedRunsAreSkippedAndUnfinishedOnesClearedAndRerun) {
  const auto dir = fresh_dir("sweep_resume");
  const auto jobs = make_sweep_jobs(dir.string(), kVariants, kNetworks, kSeeds);
  const fs::path log = dir / "calls.log";
  const auto logging_job = [&](const SweepJob& job) {
    std::ofstream(log, std::ios::app) << job.name() << "\n";
    return fake_job(job);
  };
  // A first sweep finished only some runs: run them directly.
  for (std::size_t i = 0; i < 5; ++i) fake_run(jobs[i], 40);
  // One run left half-written: a stray file and no summary.csv.
  fs::create_directories(jobs[7].run_dir());
  std::ofstream(fs::path(jobs[7].run_dir()) / "errors.csv.partial") << "t,observer\n0.03,al";
  const SweepResult r = run_sweep(jobs, quiet(dir, 2), logging_job);
  EXPECT_EQ(r.skipped, 5u);
  EXPECT_EQ(r.ran, 13u);
  EXPECT_FALSE(fs::exists(fs::path(jobs[7].run_dir()) / "errors.csv.partial"));
  EXPECT_TRUE(fs::exists(fs::path(jobs[7].run_dir()) / "summary.csv"));
  const std::string calls = slurp(log);
  EXPECT_EQ(std::count(calls.begin(), calls.end(), '\n'), 13);
  EXPECT_EQ(calls.find(jobs[0].name() + "\n"), std::string::npos);
  EXPECT_EQ(slurp(dir / "summary.csv"), reference_summary());
}

// A finished run made from another scenario than the job's (an override, a default or the file
// changed since) is stale: it is run again, and the others are still skipped.
TEST(Sweep, FinishedRunsFromAnotherScenarioAreRunAgain) {
  const auto dir = fresh_dir("sweep_stale");
  auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2, 3});
  std::map<std::string, std::string> text;  // what each job's run writes as its scenario.yaml
  const auto writing_job = [&](const SweepJob& job) {
    std::ofstream(fs::path(job.run_dir()) / "scenario.yaml", std::ios::binary) << text.at(job.name());
    return fake_job(job);
  };
  const auto set_scenario = [&](SweepJob& j, const std::string& yaml) {
    text[j.name()] = yaml;
    j.scenario_hash = scenario_yaml_hash(yaml);
  };
  for (auto& j : jobs) set_scenario(j, "particles: 100\n");
  SweepResult r = run_sweep(jobs, quiet(dir, 2), writing_job);
  EXPECT_EQ(r.ran, 3u);
  EXPECT_EQ(r.stale, 0u);
  r = run_sweep(jobs, quiet(dir, 2), writing_job);
  EXPECT_EQ(r.skipped, 3u);
  EXPECT_EQ(r.ran, 0u);
  set_scenario(jobs[1], "particles: 200\n");
  r = run_sweep(jobs, quiet(dir, 2), writing_job);
  EXPECT_EQ(r.skipped, 2u);
  EXPECT_EQ(r.stale, 1u);
  EXPECT_EQ(r.ran, 1u);
  EXPECT_EQ(slurp(fs::path(jobs[1].run_dir()) / "scenario.yaml"), "particles: 200\n");
  // A finished run without its scenario.yaml cannot be checked: it is stale too.
  fs::remove(fs::path(jobs[2].run_dir()) / "scenario.yaml");
  r = run_sweep(jobs, quiet(dir, 2), writing_job);
  EXPECT_EQ(r.stale, 1u);
  EXPECT_EQ(r.skipped, 2u);
}

TEST(Sweep, AFailingRunFailsTheSweepWithItsMessageAndResumes) {
  const auto dir = fresh_dir("sweep_fail");
  const auto jobs = make_sweep_jobs(dir.string(), kVariants, kNetworks, kSeeds);
  const fs::path trap = dir / "fail-R-good-2";
  std::ofstream(trap) << "x";
  const auto job = [&](const SweepJob& j) {
    if (j.name() == "R-good-2" && fs::exists(trap)) {
      // Dies half-way: some scores, no finish.
      EvaluatorOptions o;
      o.robot_names = {"alpha"};
      o.errors_csv_path = j.run_dir() + "/errors.csv";
      Evaluator ev(o);
      ev.score_ball(0, 0, {}, {}, {}, {});
      throw std::runtime_error("the ball left the field");
    }
    return fake_job(j);
  };
  try {
    run_sweep(jobs, quiet(dir, 1), job);
    FAIL() << "the sweep did not fail";
  } catch (const InputError&) {
    FAIL() << "not an input error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("R-good-2"), std::string::npos) << m;
    EXPECT_NE(m.find("the ball left the field"), std::string::npos) << m;
    EXPECT_NE(m.find("exit status 1"), std::string::npos) << m;
  }
  // One worker, canonical order: the 6 P runs and R-good-1 finished, nothing after the failure.
  EXPECT_EQ(count_finished(dir), 7);
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(fs::exists(fs::path(jobs[7].run_dir()) / "summary.csv"));
  fs::remove(trap);
  const SweepResult r = run_sweep(jobs, quiet(dir, 2), job);
  EXPECT_EQ(r.skipped, 7u);
  EXPECT_EQ(slurp(dir / "summary.csv"), reference_summary());
}

TEST(Sweep, ExitStatusSignalsAndMissingSummaryAreFailures) {
  const auto dir = fresh_dir("sweep_status");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2, 3, 4});
  SweepOptions o = quiet(dir, 2);
  o.keep_going = true;
  const auto job = [](const SweepJob& j) {
    if (j.seed == 1) return 3;
    if (j.seed == 2) ::raise(SIGKILL);
    if (j.seed == 3) return 0;  // claims success, writes nothing
    return fake_job(j);
  };
  try {
    run_sweep(jobs, o, job);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("3 run(s)"), std::string::npos) << m;
    EXPECT_NE(m.find("R-good-1: exit status 3"), std::string::npos) << m;
    EXPECT_NE(m.find("R-good-2: killed by signal 9"), std::string::npos) << m;
    EXPECT_NE(m.find("R-good-3: the run ended without writing"), std::string::npos) << m;
  }
  // keep_going: the last run still ran.
  EXPECT_TRUE(fs::exists(fs::path(jobs[3].run_dir()) / "summary.csv"));
}

TEST(Sweep, OneSweepAtATimePerFolder) {
  const auto dir = fresh_dir("sweep_lock");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1});
  // The inner sweep runs inside the outer one's worker, while the outer holds the lock.
  const auto nested = [&](const SweepJob& j) {
    try {
      run_sweep(jobs, quiet(dir, 1), fake_job);
    } catch (const FolderBusy& e) {
      fake_run(j, 10);
      return std::string(e.what()).find("another sweep") != std::string::npos ? 0 : 5;
    }
    return 6;
  };
  EXPECT_NO_THROW(run_sweep(jobs, quiet(dir, 1), nested));
}

TEST(Sweep, BadInputInARunIsAnInputError) {
  const auto dir = fresh_dir("sweep_input");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1});
  EXPECT_THROW(run_sweep(jobs, quiet(dir, 1), [](const SweepJob&) -> int { throw InputError("x.yaml:3:1: bad"); }),
               InputError);
}

TEST(Sweep, ProgressLinesCountRunsAndGiveAnEta) {
  const auto dir = fresh_dir("sweep_progress");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2, 3, 4});
  fake_run(jobs[0], 40);
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  SweepOptions o = quiet(dir, 1);
  o.progress = ProgressStyle::lines;
  o.progress_stream = f;
  run_sweep(jobs, o, fake_job);
  std::rewind(f);
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, f)) text += buf;
  std::fclose(f);
  EXPECT_NE(text.find("1 of 4 runs already finished, skipped"), std::string::npos) << text;
  EXPECT_NE(text.find("[2/4] R-good-2 done (ETA "), std::string::npos) << text;
  EXPECT_NE(text.find("[4/4] R-good-4 done (ETA 0 s)"), std::string::npos) << text;
}

TEST(Sweep, ProgressBarRedrawsInPlace) {
  const auto dir = fresh_dir("sweep_bar");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2});
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  SweepOptions o = quiet(dir, 2);
  o.progress = ProgressStyle::bar;
  o.progress_stream = f;
  run_sweep(jobs, o, fake_job);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  std::fclose(f);
  EXPECT_NE(text.find("\r\033[K["), std::string::npos) << text;
  EXPECT_NE(text.find("] 2/2 100 %"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(Sweep, SigintStopsTheWorkersAndTheSweepResumes) {
  const auto dir = fresh_dir("sweep_sigint");
  const auto jobs = make_sweep_jobs(dir.string(), kVariants, kNetworks, kSeeds);
  // Each run records its worker's pid, then takes 150 ms.
  const auto slow_job = [](const SweepJob& j) {
    std::ofstream(fs::path(j.run_dir()) / "pid") << ::getpid();
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    return fake_job(j);
  };
  std::fflush(nullptr);
  const pid_t sweeper = ::fork();
  ASSERT_GE(sweeper, 0);
  if (sweeper == 0) {
    int code = 0;
    try {
      run_sweep(jobs, quiet(dir, 2), slow_job);
    } catch (const SweepInterrupted& e) {
      code = e.signal_number() == SIGINT ? 42 : 43;
    } catch (...) {
      code = 44;
    }
    ::_exit(code);
  }
  // Interrupt once a few runs are done and a new one has just started (its 150 ms have barely
  // begun, so it is surely stopped mid-way).
  const auto with_pid = [&] {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir / "runs")) {
      if (fs::exists(e.path() / "pid")) names.insert(e.path().filename().string());
    }
    return names;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (count_finished(dir) < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const std::set<std::string> before = with_pid();
  while (with_pid().size() == before.size() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_GE(count_finished(dir), 3);
  ::kill(sweeper, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(sweeper, &status, 0), sweeper);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 42);
  const int finished = count_finished(dir);
  EXPECT_LT(finished, 18);
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  // Every worker that started is gone.
  int started = 0;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    if (!fs::exists(e.path() / "pid")) continue;
    ++started;
    // Empty when the worker was stopped as it began writing it.
    std::ifstream in(e.path() / "pid");
    pid_t pid = 0;
    if (!(in >> pid)) continue;
    EXPECT_NE(::kill(pid, 0), 0) << "worker " << pid << " of " << e.path() << " still runs";
  }
  EXPECT_GT(started, finished);  // some were stopped mid-way
  const SweepResult r = run_sweep(jobs, quiet(dir, 2), fake_job);
  EXPECT_EQ(r.skipped, static_cast<std::size_t>(finished));
  EXPECT_EQ(slurp(dir / "summary.csv"), reference_summary());
}

// Shards of one grid share the folder; a run another live process is staging is left to it, and
// nothing is pooled until --collect.
TEST(Sweep, AShardLeavesARunAnotherProcessRunsAndPoolsNothing) {
  const auto dir = fresh_dir("sweep_shard_elsewhere");
  const auto jobs = make_sweep_jobs(dir.string(), {"R"}, {"good"}, {1, 2, 3, 4});
  SweepOptions o = quiet(dir, 2);
  o.shard = true;
  // Another process's run of R-good-2: its staging folder, locked.
  fs::create_directories(jobs[1].run_dir() + ".partial");
  FolderLock other = FolderLock::try_acquire(jobs[1].run_dir() + ".partial", true, 0.0);
  ASSERT_TRUE(other.held());
  const pid_t child = ::fork();
  if (child == 0) {
    // The lock belongs to the open file: the child holds it for as long as it lives.
    ::pause();
    ::_exit(0);
  }
  other.release();
  const SweepResult r = run_sweep(shard_jobs(jobs, 1, 1), o, fake_job);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_EQ(r.ran, 3u);
  EXPECT_EQ(r.elsewhere, 1u);
  EXPECT_TRUE(r.summary_path.empty());
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(is_finished_run(jobs[1].run_dir()));
  EXPECT_TRUE(fs::is_directory(jobs[1].run_dir() + ".partial")) << "the other process's folder is untouched";
  // Once it is gone, the shard run again finishes the grid.
  const SweepResult again = run_sweep(jobs, o, fake_job);
  EXPECT_EQ(again.ran, 1u);
  EXPECT_EQ(again.skipped, 3u);
}

}  // namespace
}  // namespace wmsim
