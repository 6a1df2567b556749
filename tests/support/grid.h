// Lookups on the frequency and order grids of the spectra under test.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace shearer::test {

/// Index of the grid point nearest v (grid in any order; the first of equals).
inline std::size_t nearestIndex(const std::vector<double>& grid, double v) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < grid.size(); ++k)
    if (std::abs(grid[k] - v) < std::abs(grid[best] - v)) best = k;
  return best;
}

}  // namespace shearer::test
