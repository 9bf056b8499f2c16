#pragma once
// The processes of a run (docs/parallel.md). Started by mpirun (or srun), the program is one rank
// of MPI_COMM_WORLD; started alone it is the only rank and never initialises MPI, so a plain run
// costs nothing for the option.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grainbridge::dem {

using Bytes = std::vector<std::byte>;

class Communicator {
 public:
  // The world: initialised at the first call, finalised at exit.
  static Communicator& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool parallel() const { return size_ > 1; }

  bool any(bool mine) const;
  double max(double mine) const;
  double min(double mine) const;
  std::int64_t sum(std::int64_t mine) const;
  // to[r] goes to rank r; returns what each rank sent to this one.
  std::vector<Bytes> exchange(const std::vector<Bytes>& to) const;
  // The same where both sides know the sizes (expect[r] bytes come from rank r): messages go
  // only between ranks that have something to say, point to point.
  std::vector<Bytes> exchange_known(const std::vector<Bytes>& to,
                                    const std::vector<std::size_t>& expect) const;
  // Every rank's bytes, on every rank.
  std::vector<Bytes> all_gather(const Bytes& mine) const;
  // Every rank's bytes on `root` (empty elsewhere).
  std::vector<Bytes> gather(const Bytes& mine, int root) const;
  // Ends every rank of the run with `code` (after this rank has said why).
  [[noreturn]] void abort(int code) const;

 private:
  Communicator();
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

// An error that every rank of a run meets at the same point, so that each can end on its own
// without leaving another waiting: bad input, an unstable step (all ranks agree on it), or rank 0
// failing to open its outputs (it tells the others, which then throw this). Rank 0 reports it.
class AgreedError : public std::runtime_error {
 public:
  AgreedError(const std::string& what, int exit_code) : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Appends and reads plain values by their bytes (every rank runs the same binary). Eigen's
// fixed-size vectors and the structs built of them are plain data, though not formally trivially
// copyable (Eigen declares their copy constructors), so only pointers are refused.
class Packer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(!std::is_pointer_v<T>);
    // What Unpacker::get can rebuild: a view of references (PairHistoryRef) is not a value.
    static_assert(std::is_default_constructible_v<T>);
    const auto* b = reinterpret_cast<const std::byte*>(&value);
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  Bytes bytes;
};

class Unpacker {
 public:
  explicit Unpacker(const Bytes& b) : bytes_(b) {}
  template <class T>
  T get() {
    static_assert(!std::is_pointer_v<T>);
    T value;
    std::memcpy(static_cast<void*>(&value), bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  bool done() const { return at_ >= bytes_.size(); }

 private:
  const Bytes& bytes_;
  std::size_t at_ = 0;
};

}  // namespace grainbridge::dem
