#include "io/hdf5.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "testing/scratch_dir.h"

namespace exo::io {
namespace {

Provenance sample_provenance() {
  Provenance p;
  p.stage = "expert";
  p.config_hash = "abc123";
  p.input_hashes = {{"data/models/h0914v3.yaml", "ff00"}};
  p.seed = 42;
  p.git_revision = "deadbeef";
  p.executable_hash = executable_hash();
  p.program_version = program_version();
  p.start_time = utc_now_iso8601();
  p.config_yaml = "expert:\n  episodes: 3  # ünïcode ✓\n";
  return p;
}

void write_sample(const std::string& path, double scale) {
  H5Writer w(path);
  w.set_provenance(sample_provenance());
  std::vector<double> q(50 * 3);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = scale * static_cast<double>(i);
  w.write_matrix("/episode_000/q", 50, 3, q.data(), "rad", {"a", "b", "c"});
  w.write_vector("/episode_000/time", std::vector<double>(50, 0.01), "s");
  w.set_attribute("/episode_000", "seed", std::int64_t{7});
  w.set_attribute("/episode_000", "duration", 0.5);
  w.write_bytes("/figures/fig.png", std::string("\x89PNG\r\n", 6), "image/png");
  w.commit();
}

TEST(H5, WriteReadRoundTrip) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("t.h5");
  write_sample(p, 1.0);
  H5Reader r(p);
  const Matrix q = r.read_matrix("/episode_000/q");
  ASSERT_EQ(q.rows, 50u);
  ASSERT_EQ(q.cols, 3u);
  EXPECT_EQ(q.at(10, 2), 32.0);
  EXPECT_EQ(r.read_columns("/episode_000/q"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(r.read_string_attribute("/episode_000/q", "units"), "rad");
  EXPECT_EQ(r.read_int_attribute("/episode_000", "seed"), 7);
  EXPECT_DOUBLE_EQ(r.read_double_attribute("/episode_000", "duration"), 0.5);
  EXPECT_EQ(r.read_string_attribute("/", "config_hash"), "abc123");
  EXPECT_EQ(r.read_string_attribute("/", "config_yaml"), sample_provenance().config_yaml);
  EXPECT_FALSE(r.read_string_attribute("/", "end_time").empty());
  EXPECT_EQ(r.read_bytes("/figures/fig.png").substr(1, 3), "PNG");
  EXPECT_EQ(r.list("/"), (std::vector<std::string>{"episode_000", "figures"}));
  EXPECT_THROW(r.read_matrix("/nope"), InputError);
  EXPECT_THROW(r.read_string_attribute("/", "nope"), InputError);
  EXPECT_EQ(list_files(dir.path().string()), std::vector<std::string>{"t.h5"});
}

TEST(H5, UncommittedWriterLeavesNothing) {
  exo::testing::ScratchDir dir;
  {
    H5Writer w(dir.file("u.h5"));
    w.write_vector("/x", {1, 2, 3}, "m");
  }
  EXPECT_TRUE(list_files(dir.path().string()).empty());
}

TEST(H5, KilledWriterLeavesPreviousFileOpenable) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("k.h5");
  write_sample(p, 1.0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    for (;;) {
      H5Writer w(p);
      std::vector<double> big(4000000, 3.0);
      w.write_matrix("/big", 1000000, 4, big.data(), "1");
      w.commit();
    }
  }
  usleep(300000);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  H5Reader r(p);  // whichever version is there opens
  EXPECT_TRUE(r.exists("/episode_000/q") || r.exists("/big"));
}

/* Writes `text` into a /proc file of this process (the user namespace's maps); false on failure. */
bool write_proc(const char* file, const std::string& text) {
  std::ofstream f(file);
  f << text;
  f.close();
  return static_cast<bool>(f);
}

/* Writes one file as a stage does: a few big datasets that do not compress, or many small ones in groups with
   attributes (metrics.h5's shape, where a full disk stops HDF5 inside a metadata flush). */
void write_big(const std::string& path) {
  H5Writer w(path);
  w.set_provenance(sample_provenance());
  std::vector<double> v(100000);  // 800 KB that do not compress
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(static_cast<double>(i) * 1.7) * 1e3 + 1e-7 * i;
  w.write_matrix("/x", v.size(), 1, v.data(), "1");
  w.write_matrix("/y", v.size(), 1, v.data(), "1");
  w.commit();
}

void write_many_small(const std::string& path) {
  H5Writer w(path);
  w.set_provenance(sample_provenance());
  for (int g = 0; g < 40; ++g) {
    const std::string group = "/comparison/condition_" + std::to_string(g);
    for (int d = 0; d < 8; ++d) {
      std::vector<double> v(3);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(g * 31.0 + d * 7.0 + static_cast<double>(i));
      const std::string ds = group + "/metric_" + std::to_string(d);
      w.write_vector(ds, v, "rad");
      w.set_attribute(ds, "mean", v[0]);
      w.set_attribute(ds, "n", std::int64_t{3});
    }
    w.set_attribute(group, "label", "condition " + std::to_string(g));
  }
  w.commit();
}

/* A disk that fills up mid-file (a tmpfs of a few pages, mounted in a private user and mount namespace): an error
   naming the file, nothing crashes, no temp file stays behind and the destination is not created. The child ends
   as a stage's main ends, with exit() and so with HDF5's library shutdown (H5close at exit): a file or a dataset
   whose write, flush or close failed must not be left registered for the shutdown to close a second time (that
   was SIGSEGV in H5F__close_cb, exit 139 instead of the stage's 3). Sizes from one page to past the whole file,
   so that the failure comes at the create and at every point of the data (the many small datasets: every page;
   HDF5 1.10.8 cannot close a file whose metadata flush failed, so a close after such a failure freed the file
   and the writer's destructor closed it again: SIGSEGV at 8 KiB). */
TEST(H5, AFullDiskIsAnErrorNotACrash) {
  std::vector<std::pair<int, void (*)(const std::string&)>> cases;
  for (const int kib : {4, 8, 16, 64, 256, 600, 2000}) cases.emplace_back(kib, write_big);
  for (int kib = 4; kib <= 200; kib += 4) cases.emplace_back(kib, write_many_small);
  for (const auto& [kib, write] : cases) {
    testing::ScratchDir dir;
    const std::string mnt = dir.file("disk"), path = mnt + "/big.h5";
    std::filesystem::create_directories(mnt);
    const uid_t uid = ::getuid();
    const gid_t gid = ::getgid();
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      if (::unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0) _exit(77);
      if (!write_proc("/proc/self/setgroups", "deny") ||
          !write_proc("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1") ||
          !write_proc("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1"))
        _exit(77);
      if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) _exit(77);
      if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, ("size=" + std::to_string(kib) + "k").c_str()) != 0) _exit(77);
      int code = 11;  // no error at all: the disk did not fill
      try {
        write(path);
        code = std::filesystem::exists(path) ? 10 : 16;  // it fitted (10), or was not published (16)
      } catch (const WriteError& e) {
        code = std::string(e.what()).find("big.h5") != std::string::npos && e.disk_full() ? 0 : 12;
        if (std::filesystem::exists(path)) code = 15;
      } catch (const std::exception&) {
        code = 13;
      }
      bool temp_left = false;
      for (const auto& e : std::filesystem::directory_iterator(mnt))
        temp_left |= e.path().filename().string().rfind(".tmp-", 0) == 0;
      if (temp_left) code = 14;
      std::exit(code);  // atexit handlers and HDF5's shutdown run, as at the end of main
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << kib << " KiB: killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    if (WEXITSTATUS(status) == 77) GTEST_SKIP() << "no private mount namespace here";
    /* the big file fits only the largest disk; the small one fits from some size on */
    const bool fits = WEXITSTATUS(status) == 10 && (write == write_many_small || kib == 2000);
    EXPECT_TRUE(WEXITSTATUS(status) == 0 || fits)
        << kib << " KiB: exit " << WEXITSTATUS(status)
        << " (10: it fitted, 11: no error, 12: not a disk-full error naming the file, 13: another error, 14: a temp "
           "file left, 15: the file published after an error, 16: no error and nothing published)";
  }
}

TEST(H5, OpensInH5py) {
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0) GTEST_SKIP() << "python3-h5py missing";
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("py.h5");
  write_sample(p, 2.0);
  const std::string script = dir.file("check.py");
  std::ofstream(script) << "import sys, h5py\n"
                           "f = h5py.File(sys.argv[1], 'r')\n"
                           "q = f['episode_000/q']\n"
                           "assert q.shape == (50, 3), q.shape\n"
                           "assert q.compression == 'gzip' and q.shuffle and q.chunks is not None\n"
                           "assert q.attrs['units'] == 'rad'\n"
                           "assert list(q.attrs['columns']) == ['a', 'b', 'c']\n"
                           "assert q[10, 2] == 64.0\n"
                           "assert isinstance(f.attrs['config_yaml'], str) and '\\u2713' in f.attrs['config_yaml']\n"
                           "for k in ['config_hash','input_hashes','seed','git_revision','executable_hash','program_version',"
                           "'start_time','end_time']: assert k in f.attrs, k\n";
  EXPECT_EQ(std::system(("/usr/bin/python3 " + script + " " + p).c_str()), 0);
}

}  // namespace
}  // namespace exo::io
