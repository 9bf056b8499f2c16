// What the program's exit status says when the command line names no command, or its printed
// result could not be written.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "program.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::create_directories(dir);
  return dir;
}

TEST(ProgramExitStatus, AWordThatIsNoCommandIsNamedWithTheCommands) {
  const fs::path log = scratch("exit_status_unknown") / "log.txt";
  EXPECT_EQ(program::run("bogus --out x", log), 2);
  const std::string text = program::read(log);
  EXPECT_NE(text.find("'bogus' is not a command"), std::string::npos) << text;
  for (const char* command : {"check", "run", "coarse-grain", "analyze", "calibrate", "predict", "sweep"})
    EXPECT_NE(text.find(command), std::string::npos) << command << "\n" << text;
}

TEST(ProgramExitStatus, AResultThatCannotBeWrittenToStandardOutputFails) {
  ASSERT_TRUE(fs::exists("/dev/full"));
  const fs::path dir = scratch("exit_status_full");
  const std::string numbers = "numbers --rpm 15 --surface-tension 0.073";
  EXPECT_EQ(program::run(numbers, dir / "ok.txt"), 0) << program::read(dir / "ok.txt");
  // program::run sends both streams to its log; the result alone goes to the full device here.
  const int status = std::system(("'" + std::string(GRAINBRIDGE_BINARY) + "' " + numbers +
                                  " > /dev/full 2> '" + (dir / "err.txt").string() + "'")
                                     .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(program::read(dir / "err.txt").find("could not write to standard output"), std::string::npos)
      << program::read(dir / "err.txt");
}

}  // namespace
