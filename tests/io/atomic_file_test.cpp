#include "io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>

#include "core/error.h"
#include "io/hash.h"
#include "testing/scratch_dir.h"

namespace exo::io {
namespace {

TEST(AtomicFile, WritesAndReplaces) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("a.txt");
  write_file_atomic(p, "one");
  EXPECT_EQ(read_file(p), "one");
  write_file_atomic(p, "two");
  EXPECT_EQ(read_file(p), "two");
  EXPECT_EQ(list_files(dir.path().string()), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, UncommittedTempFileLeavesNothing) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("b.txt");
  {
    TempFile t(p);
    std::ofstream(t.temp()) << "partial";
    EXPECT_TRUE(file_exists(t.temp()));
  }
  EXPECT_TRUE(list_files(dir.path().string()).empty());
  EXPECT_FALSE(file_exists(p));
}

TEST(AtomicFile, WriterKilledWithSigkillLeavesPreviousFileIntact) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("c.bin");
  write_file_atomic(p, "previous content");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    /* keep writing a large new version; the parent kills us mid-way */
    const std::string big(64 << 20, 'x');
    for (;;) write_file_atomic(p, big);
  }
  usleep(150000);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::string content = read_file(p);
  EXPECT_TRUE(content == "previous content" || content == std::string(64 << 20, 'x'));
  const auto removed = remove_temp_files(dir.path().string());
  EXPECT_EQ(list_files(dir.path().string()), std::vector<std::string>{"c.bin"});
  (void)removed;
}

TEST(Hash, KnownVectorsAndFiles) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  exo::testing::ScratchDir dir;
  write_file_atomic(dir.file("h"), "abc");
  EXPECT_EQ(sha256_file(dir.file("h")), sha256_hex("abc"));
  EXPECT_THROW(sha256_file(dir.file("missing")), InputError);
}

/* a write that fails is a WriteError naming the file (exit 1 in a stage, not the input-error exit 2), and not a
   full disk unless the disk is full */
TEST(AtomicFile, UnwritableFolderNamesTheFile) {
  try {
    write_file_atomic("/proc/definitely/not/here.txt", "x");
    FAIL();
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("here.txt"), std::string::npos);
    EXPECT_FALSE(e.disk_full()) << e.what();
  }
}

}  // namespace
}  // namespace exo::io

#include "io/encoding.h"

namespace exo::io {
namespace {

TEST(Encoding, Base64KnownVectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\x89PNG\r\n\x1a\n", 8)), "iVBORw0KGgo=");
}

}  // namespace
}  // namespace exo::io

namespace exo::io {
namespace {

/* read_file takes regular files only, and only so much: a FIFO would hang the reader, a device never ends. */
TEST(ReadFile, RefusesFifosDevicesAndOversizedFiles) {
  testing::ScratchDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW((void)read_file(fifo), InputError);  // returns at once instead of blocking in open()
  EXPECT_THROW((void)read_file("/dev/zero"), InputError);
  EXPECT_THROW((void)read_file(dir.path().string()), InputError);
  std::ofstream(dir.file("big.txt")) << std::string(5000, 'x');
  EXPECT_THROW((void)read_file(dir.file("big.txt"), 4096), InputError);
  EXPECT_EQ(read_file(dir.file("big.txt"), 5000).size(), 5000u);
  try {
    (void)read_file("/dev/zero");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace exo::io
