// The thread partition of the particle rows: equal work per thread, and a slower thread's share
// shrinking to its measured speed.
#include "dem/simulation/row_partition.hpp"

#include <gtest/gtest.h>

#include <cstddef>

namespace grainbridge::dem {
namespace {

double block_work(const RowPartition& p, int b, double (*cost)(std::size_t)) {
  double w = 0.0;
  for (std::size_t i = p.begin(b); i < p.end(b); ++i) w += cost(i);
  return w;
}

double unit(std::size_t) { return 1.0; }
double heavy_front(std::size_t i) { return i < 500 ? 3.0 : 1.0; }  // 1,500 + 500 in all

TEST(RowPartition, BlocksCoverEveryRowOnceInOrder) {
  RowPartition p;
  p.cut(1001, 3, unit);
  ASSERT_EQ(p.blocks(), 3);
  EXPECT_EQ(p.begin(0), 0u);
  for (int b = 0; b + 1 < 3; ++b) EXPECT_EQ(p.end(b), p.begin(b + 1));
  EXPECT_EQ(p.end(2), 1001u);
  for (int b = 0; b < 3; ++b) EXPECT_NEAR(block_work(p, b, unit), 1001.0 / 3.0, 1.0);
  EXPECT_TRUE(p.fits(1001, 3));
  EXPECT_FALSE(p.fits(1000, 3));
  EXPECT_FALSE(p.fits(1001, 2));
}

TEST(RowPartition, EqualWorkNotEqualRows) {
  RowPartition p;
  p.cut(1000, 2, heavy_front);
  EXPECT_NEAR(block_work(p, 0, heavy_front), 1000.0, 3.0);
  EXPECT_NEAR(static_cast<double>(p.end(0)), 1000.0 / 3.0, 1.0);  // 333 heavy rows make half the work
}

TEST(RowPartition, FewerRowsThanBlocksLeavesSomeEmpty) {
  RowPartition p;
  p.cut(1, 2, unit);
  EXPECT_EQ(p.end(p.blocks() - 1), 1u);
  EXPECT_EQ(block_work(p, 0, unit) + block_work(p, 1, unit), 1.0);
}

// Thread 1 takes twice as long per unit of work: after a few measurements it holds a third.
TEST(RowPartition, ASlowerThreadGetsLessWork) {
  RowPartition p;
  p.cut(3000, 2, unit);
  int cuts = 0;
  for (int window = 0; window < 8; ++window)
    for (int step = 0; step < RowPartition::steps_per_measurement; ++step) {
      p.add_busy(0, 1e-6 * block_work(p, 0, unit));
      p.add_busy(1, 2e-6 * block_work(p, 1, unit));
      if (p.count_step()) {
        p.cut(3000, 2, unit);
        ++cuts;
      }
    }
  EXPECT_GE(cuts, 2);
  EXPECT_NEAR(block_work(p, 1, unit) / 3000.0, 1.0 / 3.0, 0.03);
  EXPECT_NEAR(p.speeds()[0] / p.speeds()[1], 2.0, 0.1);
}

// Threads as fast as each other keep their cut: no measurement moves it.
TEST(RowPartition, EvenThreadsAreNotCutAgain) {
  RowPartition p;
  p.cut(3000, 2, unit);
  for (int step = 0; step < 3 * RowPartition::steps_per_measurement; ++step) {
    p.add_busy(0, 1e-6 * block_work(p, 0, unit));
    p.add_busy(1, 1e-6 * block_work(p, 1, unit));
    EXPECT_FALSE(p.count_step());
  }
  EXPECT_DOUBLE_EQ(p.speeds()[0], 1.0);
}

}  // namespace
}  // namespace grainbridge::dem
