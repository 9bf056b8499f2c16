#pragma once
#include <stdexcept>
#include <string>
#include <utility>

namespace grainbridge {

// Bad input (a scene, a rheology file, a dump, an option): the program exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input at one key of a TOML file, what() naming the file, line and key. key() and expected()
// let a caller that wrote the file itself say what went wrong without the file's name.
class KeyError : public InputError {
 public:
  KeyError(const std::string& where, std::string key, std::string expected)
      : InputError(where + ": expected " + expected), key_(std::move(key)), expected_(std::move(expected)) {}
  const std::string& key() const { return key_; }  // the dotted path, as "drum.mu_w"
  const std::string& expected() const { return expected_; }

 private:
  std::string key_, expected_;
};

// A run that failed or became unstable: the program exits with status 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace grainbridge
