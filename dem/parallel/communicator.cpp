#include "dem/parallel/communicator.hpp"

#include <mpi.h>

#include <cstdlib>
#include <numeric>

namespace grainbridge::dem {

namespace {

// Launched by an MPI starter: Open MPI's mpirun, or a PMI/PMIx launcher such as srun.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

void finalise() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
}

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) d[r] = d[r - 1] + counts[r - 1];
  return d;
}

std::vector<Bytes> split(const Bytes& all, const std::vector<int>& counts) {
  std::vector<Bytes> out(counts.size());
  std::size_t at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    out[r].assign(all.begin() + static_cast<std::ptrdiff_t>(at),
                  all.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(counts[r])));
    at += static_cast<std::size_t>(counts[r]);
  }
  return out;
}

}  // namespace

Communicator& Communicator::world() {
  static Communicator c;
  return c;
}

Communicator::Communicator() {
  if (!launched_by_mpi()) return;
  int provided = 0;
  // Only the thread that runs the time loop calls MPI; OpenMP threads work between the calls.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  std::atexit(finalise);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

bool Communicator::any(bool mine) const {
  if (!initialised_) return mine;
  int v = mine ? 1 : 0, all = 0;
  MPI_Allreduce(&v, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return all != 0;
}

double Communicator::max(double mine) const {
  if (!initialised_) return mine;
  double all = 0.0;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return all;
}

double Communicator::min(double mine) const {
  if (!initialised_) return mine;
  double all = 0.0;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return all;
}

std::int64_t Communicator::sum(std::int64_t mine) const {
  if (!initialised_) return mine;
  std::int64_t all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

std::vector<Bytes> Communicator::exchange(const std::vector<Bytes>& to) const {
  if (!initialised_) return to;
  std::vector<int> send_counts(static_cast<std::size_t>(size_)), recv_counts(send_counts.size());
  Bytes send;
  for (std::size_t r = 0; r < to.size(); ++r) {
    send_counts[r] = static_cast<int>(to[r].size());
    send.insert(send.end(), to[r].begin(), to[r].end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> send_at = displacements(send_counts), recv_at = displacements(recv_counts);
  Bytes recv(static_cast<std::size_t>(std::accumulate(recv_counts.begin(), recv_counts.end(), 0)));
  MPI_Alltoallv(send.data(), send_counts.data(), send_at.data(), MPI_BYTE, recv.data(), recv_counts.data(),
                recv_at.data(), MPI_BYTE, MPI_COMM_WORLD);
  return split(recv, recv_counts);
}

std::vector<Bytes> Communicator::exchange_known(const std::vector<Bytes>& to,
                                                const std::vector<std::size_t>& expect) const {
  if (!initialised_) return to;
  std::vector<Bytes> from(expect.size());
  std::vector<MPI_Request> requests;
  constexpr int tag = 17;
  for (std::size_t r = 0; r < expect.size(); ++r) {
    if (expect[r] == 0) continue;
    from[r].resize(expect[r]);
    requests.emplace_back();
    MPI_Irecv(from[r].data(), static_cast<int>(expect[r]), MPI_BYTE, static_cast<int>(r), tag, MPI_COMM_WORLD,
              &requests.back());
  }
  for (std::size_t r = 0; r < to.size(); ++r) {
    if (to[r].empty()) continue;
    requests.emplace_back();
    MPI_Isend(to[r].data(), static_cast<int>(to[r].size()), MPI_BYTE, static_cast<int>(r), tag,
              MPI_COMM_WORLD, &requests.back());
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  return from;
}

std::vector<Bytes> Communicator::all_gather(const Bytes& mine) const {
  if (!initialised_) return {mine};
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> at = displacements(counts);
  Bytes all(static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0)));
  MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  return split(all, counts);
}

std::vector<Bytes> Communicator::gather(const Bytes& mine, int root) const {
  if (!initialised_) return {mine};
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD);
  if (rank_ != root) {
    MPI_Gatherv(mine.data(), count, MPI_BYTE, nullptr, nullptr, nullptr, MPI_BYTE, root, MPI_COMM_WORLD);
    return {};
  }
  const std::vector<int> at = displacements(counts);
  Bytes all(static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0)));
  MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, root,
              MPI_COMM_WORLD);
  return split(all, counts);
}

void Communicator::abort(int code) const {
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace grainbridge::dem
