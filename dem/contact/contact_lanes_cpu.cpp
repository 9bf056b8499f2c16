// Apart from contact_lanes.cpp, which is built for AVX: this test must run on any processor.
#include "dem/contact/contact_lanes.hpp"

namespace grainbridge::dem {

bool pack_kernel_available() { return __builtin_cpu_supports("avx"); }

}  // namespace grainbridge::dem
