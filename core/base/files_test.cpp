#include "cambench/base/files.h"

#include <gtest/gtest.h>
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
