#pragma once
// The stability scenes hold 2 to a few hundred grains. At that size each OpenMP parallel region of
// the time step costs more than the physics, and on a loaded machine the spinning threads make
// the runs 40x slower. Every program that includes this runs its tests on one thread.
#include <gtest/gtest.h>
#include <omp.h>

namespace grainbridge::stability {

class SingleThread : public testing::Environment {
 public:
  void SetUp() override { omp_set_num_threads(1); }
};

inline testing::Environment* const single_thread = testing::AddGlobalTestEnvironment(new SingleThread);

}  // namespace grainbridge::stability
