#include "haptic_exploration/common/atomic_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace haptic_exploration {
namespace {

namespace fs = std::filesystem;

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atomic_file_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesTheBytesAndLeavesNoTemporaryFile) {
  const std::string path = (dir_ / "state.bin").string();
  const std::string bytes("a\0b\nc", 5);
  writeFileAtomically(path, bytes);
  EXPECT_EQ(readAll(path), bytes);
  EXPECT_FALSE(fs::exists(partialFilePath(path)));
  writeFileAtomically(path, "second");
  EXPECT_EQ(readAll(path), "second");
  EXPECT_FALSE(fs::exists(partialFilePath(path)));
}

TEST_F(AtomicFile, AKilledSavesLeftoverIsReclaimedByTheNextSave) {
  const std::string path = (dir_ / "map.bin").string();
  writeFileAtomically(path, "old");
  std::ofstream(partialFilePath(path)) << "half of a killed save, much longer than the new one";
  writeFileAtomically(path, "new");
  EXPECT_EQ(readAll(path), "new");
  EXPECT_FALSE(fs::exists(partialFilePath(path)));
}

TEST_F(AtomicFile, ALeftoverOfAPathNotSavedAgainIsReclaimedUnlessASaveHoldsIt) {
  const std::string path = (dir_ / "part.bin").string();
  EXPECT_FALSE(reclaimPartialFile(path));  // nothing there
  std::ofstream(partialFilePath(path)) << "killed half";
  EXPECT_TRUE(reclaimPartialFile(path));
  EXPECT_FALSE(fs::exists(partialFilePath(path)));
  // A save in progress holds the lock on its temporary file: that one is not a leftover.
  std::ofstream(partialFilePath(path)) << "being written";
  const int fd = ::open(partialFilePath(path).c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  EXPECT_FALSE(reclaimPartialFile(path));
  EXPECT_TRUE(fs::exists(partialFilePath(path)));
  ::close(fd);
  EXPECT_TRUE(reclaimPartialFile(path));
}

TEST_F(AtomicFile, RenameDurablyReplacesTheTargetAndNamesBothFilesOnFailure) {
  const std::string from = (dir_ / "next.bin").string();
  const std::string to = (dir_ / "current.bin").string();
  writeFileAtomically(to, "old");
  writeFileAtomically(from, "new");
  renameDurably(from, to);
  EXPECT_EQ(readAll(to), "new");
  EXPECT_FALSE(fs::exists(from));
  try {
    renameDurably(from, to);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("next.bin"), std::string::npos) << what;
    EXPECT_NE(what.find("current.bin"), std::string::npos) << what;
  }
  EXPECT_EQ(readAll(to), "new");
}

TEST_F(AtomicFile, AFailedReplaceKeepsTheOldContentAndNamesTheFile) {
  // The target is a non-empty folder: the rename fails after the data were written.
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "inside");
  try {
    writeFileAtomically(target.string(), "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("occupied"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  EXPECT_FALSE(fs::exists(partialFilePath(target.string())));
}

TEST_F(AtomicFile, AMissingFolderIsNamed) {
  const std::string path = (dir_ / "no_such_folder" / "x.bin").string();
  try {
    writeFileAtomically(path, "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(writeFileAtomically("", "data"), std::invalid_argument);
}

TEST_F(AtomicFile, AFullDiskIsReportedAndTheOldFileSurvives) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // /dev/full as the folder's partial file: every write fails with ENOSPC.
  const std::string path = (dir_ / "haptic.txt").string();
  writeFileAtomically(path, "previous");
  fs::create_symlink("/dev/full", partialFilePath(path));
  EXPECT_THROW(writeFileAtomically(path, std::string(1 << 16, 'x')), std::runtime_error);
  EXPECT_EQ(readAll(path), "previous");
}

}  // namespace
}  // namespace haptic_exploration
