#pragma once
// Rows gathered in a new order: how a renumbering (the spatial sort) and writing frames in id
// order move per-particle arrays.
#include <cstddef>
#include <vector>

namespace grainbridge {

// Row k of `values` becomes old row order[k]. Rows past order.size() stay where they are.
template <class Values>
void reorder_rows(Values& values, const std::vector<std::size_t>& order) {
  const Values old = values;
  for (std::size_t k = 0; k < order.size(); ++k) values[k] = old[order[k]];
}

// The rows of `values` named by `order`, in that order.
template <class T>
std::vector<T> rows_in_order(const std::vector<T>& values, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::size_t i : order) out.push_back(values[i]);
  return out;
}

}  // namespace grainbridge
