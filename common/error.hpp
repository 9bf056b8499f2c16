#pragma once
#include <stdexcept>
#include <string>

namespace grainbridge {

// Bad input (a scene, a rheology file, a dump, an option): the program exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run that failed or became unstable: the program exits with status 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace grainbridge
