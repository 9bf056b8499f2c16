#pragma once
// The most OpenMP threads any part of grainbridge starts: the --threads options of run,
// coarse-grain, sweep, demo and study, and the `threads` keys of [coarse_grain] tables and sweep
// specs. It is more than the cores of any node we run on, and far below the point where libgomp
// cannot start the team at all: it lays out each new thread's start data (about 128 bytes) on the
// stack of the thread that opens the parallel region, so `run --threads 100000` moved the main
// thread's stack pointer 12.8 MB down, past its 8 MB, and died of a segmentation fault in the first
// parallel loop. 1024 threads take some 130 kB of it.
#include <string>

#include "common/error.hpp"

namespace grainbridge {

inline constexpr int max_threads = 1024;

// The team for a request of `requested` threads, `all` when it is 0 or less; more than
// max_threads is bad input naming `what`, for callers of the library that skip the options' checks.
inline int team_size(int requested, int all, const std::string& what) {
  if (requested > max_threads)
    throw InputError(what + ": " + std::to_string(requested) + " threads; expected at most " +
                     std::to_string(max_threads));
  return requested > 0 ? requested : all;
}

}  // namespace grainbridge
