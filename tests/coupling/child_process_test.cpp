// A failed step's status is the message its log ends with, not CLI11's "Run with --help for more
// information." trailer below an option error.
#include "coupling/pipeline/child_process.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace fs = std::filesystem;
using grainbridge::pipeline::run_step;

namespace {

struct StepDir {
  fs::path path = fs::temp_directory_path() / ("gb_child_process_" + std::to_string(::getpid()));
  StepDir() { fs::create_directories(path); }
  ~StepDir() { fs::remove_all(path); }
};

TEST(RunStep, AnOptionErrorGivesItsMessageNotTheHelpTrailer) {
  StepDir dir;
  const auto result = run_step({GRAINBRIDGE_BINARY, "predict", "--rpm", "0"}, dir.path / "predict.log");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.last_error, "--rpm: expected a number > 0, got 0");
}

TEST(RunStep, AFailedRunGivesTheLastLineOfItsLog) {
  StepDir dir;
  const auto result =
      run_step({"/bin/sh", "-c", "echo step 1; echo 'grainbridge: run failed: unstable'; echo; exit 1"},
               dir.path / "run.log");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.last_error, "grainbridge: run failed: unstable");
}

}  // namespace
