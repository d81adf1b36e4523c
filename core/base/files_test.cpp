#include "cambench/base/files.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace cambench {
namespace {

namespace fs = std::filesystem;

std::string claim_error(const fs::path& folder) {
  try {
    FolderLock lock(folder);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// What a claim on `folder` gives in a child process: 0 granted, 1 refused as in use, 2 other.
int claim_in_child(const fs::path& folder) {
  const pid_t child = fork();
  if (child == 0) {
    const std::string error = claim_error(folder);
    _exit(error.empty() ? 0 : error.find("is in use by another cambench run") != std::string::npos ? 1 : 2);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

// A directory opens as a stream that reads nothing; it used to pass for an empty file (a CDM reader
// then said "missing CCSDS_CDM_VERS").
TEST(ReadTextFileTest, ADirectoryIsNamedAsOne) {
  try {
    (void)read_text_file(::testing::TempDir());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(": is a directory, not a file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(read_text_file(::testing::TempDir() + "/cambench-no-such-file"));
}

std::string read_error(const fs::path& path, std::uintmax_t max_bytes = kMaxTextFileBytes) {
  try {
    (void)read_text_file(path, max_bytes);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Devices and binary files stop at their first NUL byte, which is named by line and column, instead
// of being read to the size bound (/dev/zero grew past 1 GB in 10 s).
TEST(ReadTextFileTest, ANulByteIsRefusedWhereItIs) {
  EXPECT_EQ(read_error("/dev/zero"),
            "/dev/zero:1:1: a NUL byte: not a text file (a binary file, or a device "
            "such as /dev/zero?)");
  EXPECT_NE(read_error("/dev/urandom").find("a NUL byte: not a text file"), std::string::npos);
  const fs::path path = fs::path(::testing::TempDir()) / "cambench-files-nul.txt";
  std::string text = "first line\nsecond";
  text += '\0';
  text += " line\n";
  write_file_atomically(path, std::string(100000, 'x') + "\n" + text);
  EXPECT_EQ(read_error(path).substr(0, path.string().size() + 7), path.string() + ":3:7: a");
  fs::remove(path);
}

// A regular file larger than the bound is refused from its size, before a byte is read: a sparse
// 64 GiB of NULs says "larger than", not "a NUL byte".
TEST(ReadTextFileTest, ALargeFileIsRefusedBeforeItIsRead) {
  const fs::path path = fs::path(::testing::TempDir()) / "cambench-files-sparse.txt";
  write_file_atomically(path, "");
  fs::resize_file(path, std::uintmax_t{1} << 36);
  EXPECT_EQ(read_error(path),
            path.string() + ": larger than 4294967296 bytes, more than a file of this kind holds");
  fs::remove(path);
}

// A pipe has no size: it is bounded as it is read (an endless writer is cut off at the bound).
TEST(ReadTextFileTest, AnEndlessPipeStopsAtTheBound) {
  const fs::path path = fs::path(::testing::TempDir()) / "cambench-files-fifo";
  fs::remove(path);
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  const pid_t writer = fork();
  if (writer == 0) {
    const int fd = open(path.c_str(), O_WRONLY);
    const std::string line(1023, 'y');
    while (write(fd, (line + "\n").data(), 1024) == 1024) {
    }
    _exit(0);  // the reader closed the pipe
  }
  EXPECT_EQ(read_error(path, std::uintmax_t{1} << 20),
            path.string() + ": larger than 1048576 bytes, more than a file of this kind holds");
  int status = 0;
  waitpid(writer, &status, 0);
  fs::remove(path);
}

TEST(FolderLockTest, ASecondClaimIsRefusedUntilTheFirstEnds) {
  const fs::path folder = fs::temp_directory_path() / ("cambench-lock-" + std::to_string(getpid())) / "out";
  fs::remove_all(folder.parent_path());
  {
    const FolderLock first(folder);  // creates the folder
    EXPECT_TRUE(fs::exists(folder / ".cambench.lock"));
    EXPECT_EQ(claim_error(folder),
              folder.string() +
                  " is in use by another cambench run (it holds .cambench.lock there): wait "
                  "for it to finish, or choose another folder");
    EXPECT_EQ(claim_in_child(folder), 1);
    EXPECT_EQ(claim_in_child(folder.parent_path()), 0);  // another folder, even one above it
  }
  EXPECT_EQ(claim_in_child(folder), 0);
  EXPECT_EQ(claim_error(folder), "");
  fs::remove_all(folder.parent_path());
}

TEST(FolderLockTest, AFolderThatCannotHoldTheLockIsNamed) {
  const fs::path file = fs::temp_directory_path() / ("cambench-lock-file-" + std::to_string(getpid()));
  write_file_atomically(file, "not a folder");
  EXPECT_NE(claim_error(file / "out").find(file.string()), std::string::npos) << claim_error(file / "out");
  fs::remove(file);
}

}  // namespace
}  // namespace cambench
