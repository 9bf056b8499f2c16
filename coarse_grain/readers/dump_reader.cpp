#include "coarse_grain/readers/dump_reader.hpp"

namespace grainbridge::coarse_grain {
}  // namespace grainbridge::coarse_grain
