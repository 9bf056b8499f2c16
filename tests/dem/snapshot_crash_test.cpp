// SIGKILL at random moments, also inside a write: every frame the writer had returned from must
// read back intact, from a fresh file and from a file continued after earlier kills.
#include <gtest/gtest.h>
#include <omp.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

#include "common/snapshot_layout.hpp"
#include "dem/io/snapshot_writer.hpp"
#include "tests/dem/snapshot_test_frames.hpp"

namespace grainbridge {
namespace {

namespace fs = std::filesystem;
namespace layout = snapshot_layout;

constexpr std::size_t particles = 400;

// Child: continues the file (dropping frames after resume_step) and writes frames until killed,
// reporting each step on `report` once write() returned.
[[noreturn]] void write_until_killed(const fs::path& path, std::int64_t resume_step, int report, bool fsync) {
  // Without fsync the child spends its time inside HDF5 rather than waiting for the disk, so the
  // kills land in the library's writes; with fsync the real configuration is exercised.
  ::setenv("GRAINBRIDGE_SNAPSHOT_FSYNC", fsync ? "1" : "0", 1);
  // A forked child has only the thread that forked: an OpenMP team the parent had started (an
  // earlier test in the same process) would wait for threads the child does not have.
  omp_set_num_threads(1);
  try {
    dem::SnapshotWriter writer(path, "name = \"crash\"\n", true, resume_step);
    for (auto step = static_cast<std::int64_t>(writer.frames());; ++step) {
      writer.write(test::test_frame(step, particles));
      if (::write(report, &step, sizeof step) != sizeof step) ::_exit(3);
    }
  } catch (...) {
    ::_exit(2);
  }
}

// Reads one reported step; -1 at the end of the pipe, or when the child reports nothing for 20 s
// (a child that hangs must fail the test, not hang it).
std::int64_t next_report(int fd) {
  pollfd ready{fd, POLLIN, 0};
  if (::poll(&ready, 1, 20000) != 1) {
    ADD_FAILURE() << "the writer reported no frame for 20 s";
    return -1;
  }
  std::int64_t step = -1;
  return ::read(fd, &step, sizeof step) == sizeof step ? step : -1;
}

// Lets the child commit `frames` frames, then kills it `delay` later, i.e. at a random point of
// a later write. Returns the last step the child reported, -1 if none.
std::int64_t kill_during_write(const fs::path& path, std::int64_t resume_step, int frames,
                               std::chrono::microseconds delay, bool fsync) {
  int pipe_fd[2];
  EXPECT_EQ(::pipe(pipe_fd), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_fd[0]);
    write_until_killed(path, resume_step, pipe_fd[1], fsync);
  }
  ::close(pipe_fd[1]);
  std::int64_t last = -1;
  for (int k = 0; k < frames; ++k) last = next_report(pipe_fd[0]);
  std::this_thread::sleep_for(delay);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself, status " << status;
  for (std::int64_t s = next_report(pipe_fd[0]); s >= 0; s = next_report(pipe_fd[0])) last = s;
  ::close(pipe_fd[0]);
  return last;
}

// Frame k of the file holds step k: every kill resumes after the last committed frame.
void expect_intact(const fs::path& path, std::int64_t reported) {
  if (!fs::exists(path)) {
    EXPECT_EQ(reported, -1) << "frames reported but no file";
    return;
  }
  const h5::Location file = layout::open_snapshots(path);
  const std::size_t frames = layout::committed_frames(file);
  ASSERT_GE(static_cast<std::int64_t>(frames), reported + 1) << "a reported frame is missing";
  for (std::size_t f = 0; f < frames; ++f) {
    const Frame read = layout::read_frame(file, f);
    ASSERT_TRUE(
        test::same_frame(read, test::sorted_by_id(test::test_frame(static_cast<std::int64_t>(f), particles))))
        << "frame " << f << " differs from what was written";
  }
}

TEST(SnapshotWriter, EveryReportedFrameSurvivesSigkillAtRandomMoments) {
  const fs::path dir = fs::temp_directory_path() / ("grainbridge_crash_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> frames_before(0, 6);
  std::uniform_int_distribution<int> delay_us(0, 40000);  // about one frame write
  int kills = 0;
  std::int64_t frames_written = 0;
  for (int run = 0; run < 4; ++run) {
    const fs::path path = dir / ("snapshots_" + std::to_string(run) + ".h5");
    std::int64_t reported_total = -1;
    for (int k = 0; k < 5; ++k, ++kills) {
      // Continue after the last committed frame, so the file keeps frame k = step k.
      const std::int64_t resume = reported_total;
      const std::int64_t reported =
          kill_during_write(path, resume < 0 ? std::numeric_limits<std::int64_t>::max() : resume,
                            frames_before(rng), std::chrono::microseconds(delay_us(rng)), run % 2 == 1);
      expect_intact(path, std::max(reported, reported_total));
      if (fs::exists(path))
        reported_total =
            static_cast<std::int64_t>(layout::committed_frames(layout::open_snapshots(path))) - 1;
    }
    frames_written += reported_total + 1;
  }
  EXPECT_GE(frames_written, 20) << "too few frames for the kills to land inside writes";  // ~60 expected
  std::cerr << kills << " kills, " << frames_written << " frames committed in total\n";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace grainbridge
