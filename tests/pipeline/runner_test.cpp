// The runner end to end: real exo-pipeline, real stage processes (exo-selftest), real files.
#include "pipeline/runner.h"

#include <fcntl.h>
#include <gtest/gtest.h>

#include <iterator>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "io/atomic_file.h"
#include "io/hash.h"
#include "io/hdf5.h"
#include "testing/run_command.h"
#include "testing/scratch_dir.h"

namespace exo::pipeline {
namespace {

const char* kPipeline =
    "# test pipeline\n"
    "seed: 1\n"
    "stages:\n"
    "  a: {cmd: exo-selftest, config: [selftest.a], outputs: [a.txt]}\n"
    "  b: {cmd: exo-selftest, config: [selftest.b], inputs: [a/a.txt], outputs: [b.txt, b.h5]}\n"
    "  c: {cmd: exo-selftest, config: [selftest.c], inputs: [b/b.txt], outputs: [c.txt]}\n"
    "  d: {cmd: exo-selftest, config: [selftest.d], outputs: [d.txt]}\n"
    "selftest:\n"
    "  a: {value: x}\n"
    "  b: {value: y}\n"
    "  c: {value: z}\n"
    "  d: {value: w}\n"
    "profiles: {paper: {}, quick: {}}\n";

class Runner : public ::testing::Test {
 protected:
  void SetUp() override { write(kPipeline); }
  void write(const std::string& yaml) { std::ofstream(dir_.file("pipeline.yaml")) << yaml; }
  std::string edit(const std::string& from, const std::string& to) {
    std::string y = io::read_file(dir_.file("pipeline.yaml"));
    const auto pos = y.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    y.replace(pos, from.size(), to);
    write(y);
    return y;
  }
  /* `run` in the background (output discarded); returns its pid once stage b has staged a temp output, or -1 (the
     child killed) when it never does within 10 s */
  pid_t start_run_until_b_stages() {
    const pid_t child = ::fork();
    if (child < 0) return -1;
    if (child == 0) {
      const int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, 1);
      ::dup2(devnull, 2);
      ::execl("/bin/sh", "sh", "-c", cmd("run").c_str(), nullptr);
      _exit(127);
    }
    const auto b_dir = dir_.path() / "data/runs/paper/b";
    for (int i = 0; i < 500; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      for (const auto& e : std::filesystem::directory_iterator(b_dir))
        if (e.path().filename().string().rfind(".tmp-", 0) == 0) return child;
    }
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    return -1;
  }
  void expect_no_temp_files() const {
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir_.path() / "data"))
      EXPECT_NE(e.path().filename().string().rfind(".tmp-", 0), 0u) << "temp file left: " << e.path();
  }
  std::string cmd(const std::string& args) const {
    return "cd " + dir_.path().string() + " && exec " + exo::testing::bin("exo-pipeline") + " " + args +
           " --config pipeline.yaml";
  }
  exo::testing::CommandResult run(const std::string& args = "") {
    return exo::testing::run_command(cmd("run " + args));
  }
  /* the stages a run started, from its ": running (" lines */
  static std::set<std::string> started(const std::string& out) {
    std::set<std::string> s;
    std::regex re("\\] ([a-z]+): running");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator(); ++it) {
      s.insert((*it)[1]);
    }
    return s;
  }
  std::string out_file(const std::string& stage, const std::string& f) const {
    return dir_.file("data/runs/paper/" + stage + "/" + f);
  }
  exo::testing::ScratchDir dir_;
};

using Set = std::set<std::string>;

TEST_F(Runner, FirstRunRunsAllSecondRunsNone) {
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(started(r.output), (Set{"a", "b", "c", "d"}));
  EXPECT_NE(r.output.find("done in"), std::string::npos);
  EXPECT_NE(r.output.find("wrote 2 outputs"), std::string::npos) << "summary line of b";
  EXPECT_TRUE(io::file_exists(out_file("b", "summary.json")));
  r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(started(r.output).empty()) << r.output;
  EXPECT_NE(r.output.find("ran 0 stages, 4 up to date"), std::string::npos) << r.output;
  /* outputs carry provenance */
  io::H5Reader h5(out_file("b", "b.h5"));
  EXPECT_EQ(h5.read_string_attribute("/", "stage"), "b");
  EXPECT_FALSE(h5.read_string_attribute("/", "config_hash").empty());
  EXPECT_NE(h5.read_string_attribute("/", "input_hashes").find("a/a.txt"), std::string::npos);
}

TEST_F(Runner, DryRunAndStatusGiveReasons) {
  auto r = run("--dry-run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("run  a                never run"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "data" / "runs" / "paper" / "a")) << "dry run ran nothing";
  ASSERT_EQ(run().exit_code, 0);
  edit("b: {value: y}", "b: {value: y2}");
  r = run("--dry-run");
  EXPECT_NE(r.output.find("ok   a                up to date"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run  b                config selftest.b.value changed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run  c                after b reruns"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ok   d                up to date"), std::string::npos) << r.output;
  r = exo::testing::run_command(cmd("status"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("2 of 4 stages would run"), std::string::npos) << r.output;
}

TEST_F(Runner, ConfigChangeRerunsThatStageAndDownstreamOnly) {
  ASSERT_EQ(run().exit_code, 0);
  edit("b: {value: y}", "b: {value: y2}");
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(started(r.output), (Set{"b", "c"}));
  /* an input edited by hand reruns its reader */
  std::ofstream(out_file("a", "a.txt")) << "tampered";
  r = run("--dry-run");
  EXPECT_NE(r.output.find("run  a                output a.txt changed since it was written"), std::string::npos)
      << r.output;
}

TEST_F(Runner, CommentsFormattingAndEquivalentNumbersRerunNothing) {
  ASSERT_EQ(run().exit_code, 0);
  std::string y = kPipeline;
  y = "# a new comment\n" + y;
  y.replace(y.find("a: {value: x}"), 13, "a:   {value: x}   # same value");
  write(y);
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(started(r.output).empty()) << r.output;
  /* 1e-4 and 0.0001 are the same number */
  edit("d: {value: w}", "d: {value: w, sleep_s: 1e-4}");
  ASSERT_EQ(run().exit_code, 0);
  edit("sleep_s: 1e-4", "sleep_s: 0.0001");
  r = run();
  EXPECT_TRUE(started(r.output).empty()) << r.output;
}

TEST_F(Runner, TouchingFilesWithoutChangingThemRerunsNothing) {
  ASSERT_EQ(run().exit_code, 0);
  const auto later = std::filesystem::file_time_type::clock::now() + std::chrono::hours(1);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir_.path())) {
    if (e.is_regular_file()) std::filesystem::last_write_time(e.path(), later);
  }
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(started(r.output).empty()) << r.output;
}

TEST_F(Runner, ByteIdenticalOutputsDoNotMakeLaterStagesStale) {
  edit("b: {value: y}", "b: {value: y, constant: true}");
  ASSERT_EQ(run().exit_code, 0);
  edit("a: {value: x}", "a: {value: x2}");
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(started(r.output), (Set{"a", "b"})) << "b's output is unchanged, so c stays up to date";
}

/* `cmd` names only the stage executables the build lists: a test binary, a tool or the runner itself beside them in
   bin/ is refused by validate and by run, at the stage's line:col; the undocumented --bin-dir is gone */
TEST_F(Runner, CmdIsOneOfTheBuildsStageExecutables) {
  const std::string list = io::read_file(exo::testing::bin("exo-stages.list"));
  EXPECT_NE(list.find("exo-train\n"), std::string::npos) << list;
  EXPECT_NE(list.find("exo-selftest\n"), std::string::npos) << list;
  EXPECT_EQ(list.find("exo-pipeline"), std::string::npos) << list;
  EXPECT_EQ(list.find("test_"), std::string::npos) << list;
  for (const std::string exe : {"test_pipeline_config", "exo-pipeline", "exo-sim"}) {
    ASSERT_TRUE(io::file_exists(exo::testing::bin(exe))) << exe << " exists in bin/, so only the list refuses it";
    write(kPipeline);
    edit("d: {cmd: exo-selftest", "d: {cmd: " + exe);
    for (const char* verb : {"validate", "run"}) {
      const auto r = exo::testing::run_command(cmd(verb));
      EXPECT_EQ(r.exit_code, 2) << verb << " " << exe << ": " << r.output;
      EXPECT_NE(r.output.find("pipeline.yaml:7:"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("stages.d.cmd"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("is not a stage executable of this build"), std::string::npos) << r.output;
    }
    EXPECT_FALSE(std::filesystem::exists(dir_.path() / "data/runs/paper/d")) << exe << " must not have run";
  }
  write(kPipeline);
  const auto r = exo::testing::run_command(cmd("run --bin-dir /tmp"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown option \"--bin-dir\""), std::string::npos) << r.output;
}

TEST_F(Runner, SelectionFlags) {
  ASSERT_EQ(run("--until b").exit_code, 0);
  EXPECT_TRUE(io::file_exists(out_file("b", "b.txt")));
  EXPECT_FALSE(io::file_exists(out_file("c", "c.txt")));
  auto r = run("--only d");
  EXPECT_EQ(started(r.output), (Set{"d"}));
  r = run("--force a --only a");
  EXPECT_EQ(started(r.output), (Set{"a"}));
  EXPECT_NE(r.output.find("running (forced)"), std::string::npos);
  r = run("--from c");
  EXPECT_EQ(started(r.output), (Set{"c"}));
  r = run("--only nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--only nope: no such stage (stages: a, b, c, d)"), std::string::npos) << r.output;
}

TEST_F(Runner, FailureStopsUnlessKeepGoing) {
  edit("b: {value: y}", "b: {value: y, fail: true}");
  auto r = run();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("b: FAILED (exit 1)"), std::string::npos) << r.output;
  EXPECT_FALSE(io::file_exists(out_file("d", "d.txt")));
  r = run("--keep-going");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("c: not run (b failed)"), std::string::npos) << r.output;
  EXPECT_TRUE(io::file_exists(out_file("d", "d.txt")));
  /* a declared output that is not written is a failure, never a success */
  edit("b: {value: y, fail: true}", "b: {value: y, skip_output: b.h5}");
  r = run();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("without writing its declared output b.h5"), std::string::npos) << r.output;
}

TEST_F(Runner, SecondRunIsRefusedWhileTheLockIsHeld) {
  std::filesystem::create_directories(dir_.path() / "data/runs/paper");
  const std::string lock = dir_.file("data/runs/paper/.run.lock");
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = "4242\n";
  ASSERT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  auto r = run();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("another run holds"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(pid 4242)"), std::string::npos) << r.output;
  ::close(fd);
  r = run();
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

class RunnerSignal : public Runner, public ::testing::WithParamInterface<int> {};

TEST_P(RunnerSignal, MidStageStopsCleanlyAndTheNextRunResumes) {
  const int sig = GetParam();
  ASSERT_EQ(run().exit_code, 0);
  edit("b: {value: y}", "b: {value: y2, sleep_s: 60}");
  /* stop the runner once stage b has staged its temp output */
  const pid_t child = start_run_until_b_stages();
  ASSERT_GT(child, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(child, sig);
  int status = 0;
  ::waitpid(child, &status, 0);
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + (sig == SIGHUP ? SIGTERM : sig));  // SIGHUP stops like SIGTERM
  EXPECT_LT(stop_s, 5.0);
  expect_no_temp_files();
  /* b's previous outputs are intact and the next run resumes at b */
  EXPECT_TRUE(io::file_exists(out_file("b", "b.txt")));
  edit("sleep_s: 60", "sleep_s: 0");
  auto r = run();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(started(r.output), (Set{"b", "c"})) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Signals, RunnerSignal, ::testing::Values(SIGTERM, SIGINT, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(i.param == SIGTERM ? "sigterm" : i.param == SIGINT ? "sigint" : "sighup");
                         });

/* processes whose command line mentions `needle` (from /proc) */
int processes_mentioning(const std::string& needle) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    n += cmdline.find(needle) != std::string::npos && cmdline.find("exo-selftest") != std::string::npos;
  }
  return n;
}

/* The stage is tied to its runner: a runner killed by SIGKILL (no chance to forward anything) takes the stage with
   it, which stops cooperatively, publishes nothing and leaves no temp file. */
TEST_F(Runner, AStageDoesNotOutliveAKilledRunner) {
  ASSERT_EQ(run().exit_code, 0);
  edit("b: {value: y}", "b: {value: y2, sleep_s: 60}");
  const pid_t child = start_run_until_b_stages();  // cmd() execs: the SIGKILL hits the runner
  ASSERT_GT(child, 0);
  ASSERT_GE(processes_mentioning(dir_.path().string()), 1);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  int left = 1;
  for (int i = 0; i < 250 && left > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    left = processes_mentioning(dir_.path().string());
  }
  EXPECT_EQ(left, 0) << "the stage outlived its runner";
  expect_no_temp_files();
  EXPECT_EQ(io::read_file(out_file("b", "b.txt")).find("y2"), std::string::npos) << "the orphan published";
}

/* A stage run by hand holds its stage folder (.stage.lock): a second copy of it, by hand or from a pipeline run,
   refuses to start instead of removing the first one's temp files and publishing over it. */
TEST_F(Runner, AStageRunByHandHoldsItsFolder) {
  ASSERT_EQ(run().exit_code, 0);
  /* long enough that the checks below, even on a loaded machine, happen while the first copy still works */
  edit("b: {value: y}", "b: {value: y2, sleep_s: 6}");
  const std::string by_hand = "cd " + dir_.path().string() + " && exec " + exo::testing::bin("exo-selftest") +
                              " --config pipeline.yaml --stage b";
  const pid_t first = ::fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl("/bin/sh", "sh", "-c", by_hand.c_str(), nullptr);
    _exit(127);
  }
  std::string temp;
  for (int i = 0; i < 500 && temp.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (const auto& e : std::filesystem::directory_iterator(dir_.path() / "data/runs/paper/b"))
      if (e.path().filename().string().rfind(".tmp-b.txt.", 0) == 0) temp = e.path().string();  // staged for 6 s
  }
  ASSERT_FALSE(temp.empty()) << "the hand-run stage never staged its output";
  auto r = exo::testing::run_command(by_hand);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("stage b: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(".stage.lock is held by pid " + std::to_string(first)), std::string::npos) << r.output;
  r = run("--force b");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("b: not run: "), std::string::npos) << r.output;
  EXPECT_TRUE(io::file_exists(temp)) << "the runner removed the running stage's temp file";
  int status = 0;
  ASSERT_EQ(::waitpid(first, &status, 0), first);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_NE(io::read_file(out_file("b", "b.txt")).find("y2"), std::string::npos) << "the first run published";
  expect_no_temp_files();
}

/* A full disk (a tmpfs filled to the last page, mounted in a private user and mount namespace) is exit 3 with a
   message saying so, from a stage run by hand and from the runner; no temp file stays, the outputs already
   published stay intact, and once there is space again the run completes (every real HDF5 stage: stages/full_disk). */
TEST_F(Runner, AFullDiskIsExitThreeAndLosesNothing) {
  const auto runs = dir_.path() / "tmpfs";
  std::filesystem::create_directories(runs);
  const std::string R = runs.string(), copy = (dir_.path() / "copy").string();
  const std::string pipeline = exo::testing::bin("exo-pipeline") + " run --config pipeline.yaml --runs-dir " + R;
  const std::string by_hand = exo::testing::bin("exo-selftest") + " --config pipeline.yaml --stage b --runs-dir " + R;
  const std::string script =
      "set -u; mount -t tmpfs -o size=1m tmpfs " + R + " || exit 77; cd " + dir_.path().string() + "; " + pipeline +
      " >/dev/null; echo first=$?; dd if=/dev/zero of=" + R + "/fill bs=4096 2>/dev/null; " + by_hand +
      " 2>&1; echo by_hand=$?; " + pipeline + " --force b 2>&1; echo runner=$?; find " + R +
      " -name '.tmp-*' -printf 'TEMP-LEFT %p\\n'; cp -a " + R + " " + copy + "; rm " + R + "/fill; " + pipeline +
      " --force b >/dev/null; echo freed=$?";
  std::ofstream(dir_.file("full.sh")) << script;
  const auto r = exo::testing::run_command("unshare -rm sh " + dir_.file("full.sh") + " 2>&1");
  if (r.exit_code == 77 || r.output.find("unshare failed") != std::string::npos)
    GTEST_SKIP() << "no private mount namespace here: " << r.output;
  EXPECT_NE(r.output.find("first=0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("disk full: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("by_hand=3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the disk is full"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("runner=3"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("TEMP-LEFT "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("freed=0"), std::string::npos) << r.output;
  /* what the failed runs left: the first run's outputs, whole */
  io::H5Reader h5(copy + "/paper/b/b.h5");
  EXPECT_EQ(h5.read_string_attribute("/", "stage"), "b");
  EXPECT_NE(io::read_file(copy + "/paper/b/b.txt").find("y"), std::string::npos);
}

/* A lock file that does not parse is a loud error naming it, never a silent "nothing has run". */
TEST_F(Runner, ADamagedLockIsALoudError) {
  ASSERT_EQ(run().exit_code, 0);
  const std::string lock = (dir_.path() / "data/runs/paper/pipeline.lock").string();
  ASSERT_TRUE(io::file_exists(lock));
  std::ofstream(lock) << "{\"stages\": [unterminated";
  const auto r = run();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("pipeline.lock"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not parse"), std::string::npos) << r.output;
}

TEST_F(Runner, StageExecutableRunsOnItsOwn) {
  const std::string base = "cd " + dir_.path().string() + " && " + exo::testing::bin("exo-selftest") +
                           " --config pipeline.yaml";
  auto r = exo::testing::run_command(base + " --stage a");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("a: wrote 1 outputs"), std::string::npos) << r.output;
  EXPECT_TRUE(io::file_exists(out_file("a", "a.txt")));
  const std::string summary = io::read_file(out_file("a", "summary.json"));
  EXPECT_NE(summary.find("\"bytes\": "), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"git_revision\""), std::string::npos) << summary;
  /* the binary that wrote it, as the runner's lock hashes it */
  EXPECT_NE(summary.find("\"executable_hash\": \"" + io::sha256_file(exo::testing::bin("exo-selftest")) + "\""),
            std::string::npos)
      << summary;
  /* b needs a's output: present now */
  EXPECT_EQ(exo::testing::run_command(base + " --stage b --profile paper").exit_code, 0);
  /* several stages share the executable: --stage is required; bad names and inputs are input errors (2) */
  r = exo::testing::run_command(base);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("pass --stage NAME"), std::string::npos) << r.output;
  EXPECT_EQ(exo::testing::run_command(base + " --stage nope").exit_code, 2);
  std::filesystem::remove(out_file("b", "b.txt"));
  r = exo::testing::run_command(base + " --stage c");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("run stage b first"), std::string::npos) << r.output;
}

TEST_F(Runner, ProfilesHaveSeparateRunFolders) {
  edit("quick: {}", "quick: {selftest: {a: {value: q}}}");
  ASSERT_EQ(run("--profile quick").exit_code, 0);
  EXPECT_EQ(io::read_file(dir_.file("data/runs/quick/a/a.txt")).substr(0, 2), "q\n");
  EXPECT_FALSE(io::file_exists(out_file("a", "a.txt")));
  auto r = run("--profile quick");
  EXPECT_TRUE(started(r.output).empty());
}

}  // namespace
}  // namespace exo::pipeline
