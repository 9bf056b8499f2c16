#pragma once
// The most OpenMP threads any part of grainbridge starts: the --threads options of run,
// coarse-grain, sweep, demo and study, and the `threads` keys of [coarse_grain] tables and sweep
// specs. It is more than the cores of any node we run on, and far below the point where libgomp
// cannot start the team at all: it lays out each new thread's start data (about 128 bytes) on the
// stack of the thread that opens the parallel region, so `run --threads 100000` moved the main
// thread's stack pointer 12.8 MB down, past its 8 MB, and died of a segmentation fault in the first
// parallel loop. 1024 threads take some 130 kB of it.
namespace grainbridge {

inline constexpr int max_threads = 1024;

}  // namespace grainbridge
