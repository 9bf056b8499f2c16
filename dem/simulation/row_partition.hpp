#pragma once
// Which OpenMP thread works on which particle rows in one loop of a step (docs/dem.md, "Speed").
// The loop hands block b of rows to thread b, step after step, so a thread keeps its particles,
// their pair histories and buffer entries in its own core's cache. The blocks are cut so that each
// thread's expected time is the same: a row costs what the loop does for it, at the speed measured
// for that thread in that loop, so a slower core gets fewer rows. Which thread computes a row does not change
// what it computes: the results do not depend on the partition.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grainbridge::dem {

class RowPartition {
 public:
  // Cuts rows [0, n) into `blocks` ranges of equal expected time; cost(i) > 0 is row i's work.
  template <class Cost>
  void cut(std::size_t n, int blocks, Cost&& cost);
  bool fits(std::size_t n, int blocks) const { return rows_ == n && this->blocks() == blocks; }
  int blocks() const { return static_cast<int>(begin_.size()) - 1; }
  std::size_t begin(int b) const { return begin_[static_cast<std::size_t>(b)]; }
  std::size_t end(int b) const { return begin_[static_cast<std::size_t>(b) + 1]; }
  // Thread b spent `seconds` in its rows. Called by that thread alone.
  void add_busy(int b, double seconds) { busy_[static_cast<std::size_t>(b)] += seconds; }
  // A step ran with each block on its own thread. Every `steps_per_measurement` such steps, each
  // thread's speed (the work it did over its busy time) moves the estimate half-way; returns
  // true when the threads' busy times then differ by more than 5 %: time to cut again.
  bool count_step();
  const std::vector<double>& speeds() const { return speed_; }

  static constexpr int steps_per_measurement = 200;

 private:
  std::size_t rows_ = 0;
  std::vector<std::size_t> begin_{0};
  std::vector<double> work_;    // summed cost of each block's rows
  std::vector<double> speed_;   // relative speed of each thread (work per second, mean 1)
  std::vector<double> worked_;  // cost done by each thread since the last measurement
  std::vector<double> busy_;    // seconds each thread was busy since then
  std::vector<double> row_;     // the last cut's cost per row (kept: a cut runs at every rebuild)
  int steps_ = 0;
};

template <class Cost>
void RowPartition::cut(std::size_t n, int blocks, Cost&& cost) {
  const auto nb = static_cast<std::size_t>(blocks < 1 ? 1 : blocks);
  if (speed_.size() != nb) speed_.assign(nb, 1.0);
  row_.resize(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += row_[i] = cost(i);
  double speed_sum = 0.0;
  for (double s : speed_) speed_sum += s;
  begin_.assign(nb + 1, n);
  begin_[0] = 0;
  work_.assign(nb, 0.0);
  std::size_t i = 0;
  double done = 0.0, share_end = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    begin_[b] = i;
    share_end += total * speed_[b] / speed_sum;
    while (i < n && (b + 1 == nb || done + 0.5 * row_[i] < share_end)) {
      done += row_[i];
      work_[b] += row_[i];
      ++i;
    }
  }
  begin_[nb] = n;
  rows_ = n;
  if (busy_.size() != nb) {
    busy_.assign(nb, 0.0);
    worked_.assign(nb, 0.0);
    steps_ = 0;
  }
}

inline bool RowPartition::count_step() {
  const auto nb = static_cast<std::size_t>(blocks());
  if (nb < 2) return false;
  for (std::size_t b = 0; b < nb; ++b) worked_[b] += work_[b];
  if (++steps_ < steps_per_measurement) return false;
  const auto [shortest, longest] = std::minmax_element(busy_.begin(), busy_.end());
  const bool uneven = *longest > 1.05 * *shortest;
  bool measured = true;
  for (std::size_t b = 0; b < nb; ++b) measured = measured && busy_[b] > 0.0 && worked_[b] > 0.0;
  if (measured) {  // a thread without rows or time tells nothing
    double mean = 0.0;
    for (std::size_t b = 0; b < nb; ++b) mean += worked_[b] / busy_[b] / static_cast<double>(nb);
    for (std::size_t b = 0; b < nb; ++b) speed_[b] = 0.5 * speed_[b] + 0.5 * worked_[b] / busy_[b] / mean;
  }
  busy_.assign(nb, 0.0);
  worked_.assign(nb, 0.0);
  steps_ = 0;
  return measured && uneven;
}

}  // namespace grainbridge::dem
