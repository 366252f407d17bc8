// Input files are regular files of a stated size (issue 21 §3): /dev/zero, a FIFO, a folder
// or a file above the limit is a one-line error naming the path and what it is, before any
// read (a read of /dev/zero would run until memory is gone, a FIFO would block).
#include "io/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/core/test_support/expect_input_error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;
using test_support::ExpectInputError;

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wedgeshift_input_file_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(InputFileTest, ARegularFileIsRead) {
  std::ofstream(dir_ / "a.yaml") << "name: x\n";
  EXPECT_EQ(ReadInputFile((dir_ / "a.yaml").string(), "a YAML file"), "name: x\n");
}

TEST_F(InputFileTest, DevicesFifosAndFoldersAreRefusedNamingWhatTheyAre) {
  ExpectInputError([] { ReadInputFile("/dev/zero", "a scenario file"); },
                   {"/dev/zero", "character device", "not a regular file", "a scenario file"});
  const std::string fifo = (dir_ / "pipe.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectInputError([&] { ReadInputFile(fifo, "a study file"); },
                   {fifo, "FIFO", "not a regular file", "a study file"});
  ExpectInputError([&] { ReadInputFile(dir_.string(), "a CSV log"); },
                   {dir_.string(), "it is a directory", "a CSV log"});
  ExpectInputError([&] { ReadInputFile((dir_ / "nope.yaml").string(), "a mapping file"); },
                   {"nope.yaml", "no such file", "a mapping file"});
}

TEST_F(InputFileTest, AFileAboveTheLimitIsRefusedWithBothSizes) {
  std::ofstream(dir_ / "big.csv") << std::string(3 << 20, 'x');
  ExpectInputError([&] { CheckInputFile((dir_ / "big.csv").string(), "a CSV log", 1 << 20); },
                   {"big.csv", "3 MiB", "above the limit of 1 MiB", "a CSV log"});
  EXPECT_NO_THROW(CheckInputFile((dir_ / "big.csv").string(), "a CSV log", 4 << 20));
}

}  // namespace
}  // namespace wedgeshift
