#include "coarse_grain/accumulation/deposition.hpp"

#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>

#include "common/error.hpp"
#include "common/thread_limit.hpp"

namespace grainbridge::coarse_grain {

namespace {

using Matrix3 = Eigen::Matrix3d;

// Inclusive index ranges of the grid points a source can reach; empty when lo > hi.
struct Box {
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};
  bool empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }
};

Box reach_box(const Grid& grid, int dimension, const Vec3& lo, const Vec3& hi, double reach) {
  Box box;
  for (int a = 0; a < 3; ++a) {
    if (a >= dimension) {
      box.lo[a] = 0, box.hi[a] = grid.n[a] - 1;
      continue;
    }
    // Slightly generous, so that a point at exactly the reach is left to the kernel to decide.
    const double first = (lo[a] - reach - grid.origin[a]) / grid.spacing[a] - 0.5 - 1e-9;
    const double last = (hi[a] + reach - grid.origin[a]) / grid.spacing[a] - 0.5 + 1e-9;
    box.lo[a] = std::max(0, static_cast<int>(std::ceil(std::max(first, -1.0))));
    box.hi[a] = std::min(grid.n[a] - 1, static_cast<int>(std::floor(std::min(last, double(grid.n[a])))));
  }
  return box;
}

// Grid point in resolved coordinates.
Vec3 resolved_point(const Grid& grid, int dimension, int i, int j, int k) {
  Vec3 p = grid.point(i, j, k);
  for (int a = dimension; a < 3; ++a) p[a] = 0.0;
  return p;
}

// Row lists of scatter, kept from frame to frame so that their pages are touched only once.
struct RowLists {
  std::vector<std::size_t> start, fill;
  std::vector<std::uint32_t> members;
};

// Calls visit(source, i, j, k) for every source and grid point of its box, parallel over grid
// rows (j, k); inside a row, sources come in their order. Returns the number of visits.
template <class Visit>
std::uint64_t scatter(const Grid& grid, const std::vector<Box>& boxes, int threads, RowLists& lists,
                      Visit&& visit) {
  const int rows = grid.n[1] * grid.n[2];
  std::vector<std::size_t>& start = lists.start;
  start.assign(rows + 1, 0);
  for (const Box& b : boxes)
    if (!b.empty())
      for (int k = b.lo[2]; k <= b.hi[2]; ++k)
        for (int j = b.lo[1]; j <= b.hi[1]; ++j) ++start[k * grid.n[1] + j + 1];
  for (int r = 0; r < rows; ++r) start[r + 1] += start[r];
  std::vector<std::size_t>& fill = lists.fill;
  fill.assign(start.begin(), start.end() - 1);
  std::vector<std::uint32_t>& members = lists.members;
  if (members.size() < start.back()) members.resize(start.back());
  for (std::size_t s = 0; s < boxes.size(); ++s) {
    const Box& b = boxes[s];
    if (b.empty()) continue;
    for (int k = b.lo[2]; k <= b.hi[2]; ++k)
      for (int j = b.lo[1]; j <= b.hi[1]; ++j)
        members[fill[k * grid.n[1] + j]++] = static_cast<std::uint32_t>(s);
  }
  std::uint64_t visits = 0;
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads) reduction(+ : visits)
  for (int r = 0; r < rows; ++r) {
    const int j = r % grid.n[1], k = r / grid.n[1];
    for (std::size_t m = start[r]; m < start[r + 1]; ++m) {
      const Box& b = boxes[members[m]];
      for (int i = b.lo[0]; i <= b.hi[0]; ++i) visit(members[m], i, j, k);
      visits += static_cast<std::uint64_t>(b.hi[0] - b.lo[0] + 1);
    }
  }
  return visits;
}

int thread_count(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

inline void add_tensor(double* target, const Matrix3& t, double weight) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) target[3 * a + b] += t(a, b) * weight;
}

Boundary boundary_of_wall(std::int64_t partner) {
  if (partner == wall_id::drum_mantle || partner == wall_id::lifter) return Boundary::mantle;
  if (partner == wall_id::end_plate_front) return Boundary::front;
  if (partner == wall_id::end_plate_back) return Boundary::back;
  return Boundary::planes;
}

// A contact's contribution: the kernel averaged from `start` along `segment` (resolved
// coordinates), weighted by force (x) arm; and, for boundary contacts, the force at the contact.
// The stresses force (x) arm are formed at each grid point as (f_a arm_b) psi, the same products
// as a stored tensor times psi, so that a source stays small in memory.
struct ContactSource {
  Vec3 start, segment;
  Vec3 force, capillary_force, arm;
  LineSegment line;  // prepared by deposit_arms
  bool has_capillary = false;
};

// target += (f arm^T) * weight, element by element in the order of add_tensor.
inline void add_outer(double* __restrict target, const Vec3& f, const Vec3& arm, double weight) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) target[3 * a + b] += (f[a] * arm[b]) * weight;
}
struct BoundarySource {
  Vec3 point;  // resolved contact point
  Vec3 force;
  Boundary boundary;
};

class IdIndex {
 public:
  explicit IdIndex(const std::vector<std::int64_t>& ids) : identity_(true) {
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (ids[k] != static_cast<std::int64_t>(k)) identity_ = false;
    if (!identity_)
      for (std::size_t k = 0; k < ids.size(); ++k) map_.emplace(ids[k], k);
    size_ = ids.size();
  }
  std::size_t operator()(std::int64_t id) const {
    if (identity_) {
      if (id >= 0 && static_cast<std::size_t>(id) < size_) return static_cast<std::size_t>(id);
    } else if (const auto it = map_.find(id); it != map_.end()) {
      return it->second;
    }
    throw InputError("contact names particle id " + std::to_string(id) + ", which is not in the frame");
  }

 private:
  bool identity_;
  std::size_t size_ = 0;
  std::unordered_map<std::int64_t, std::size_t> map_;
};

void check_frame(const Frame& f) {
  const std::size_t n = f.size();
  if (f.position.size() != n || f.velocity.size() != n || f.radius.size() != n || f.mass.size() != n)
    throw InputError("frame at step " + std::to_string(f.step) +
                     ": expected id, position, velocity, radius and mass for every particle");
  const auto& c = f.contacts;
  if (c.branch.size() != c.size() || c.force_normal.size() != c.size() ||
      c.force_tangential.size() != c.size() ||
      (!c.force_capillary.empty() && c.force_capillary.size() != c.size()))
    throw InputError("frame at step " + std::to_string(f.step) +
                     ": expected branch, normal and tangential force for every contact");
}

std::uint64_t deposit_arms(std::vector<ContactSource>& arms, const Kernel& kernel, const Grid& grid,
                           int threads, RowLists& lists, Sums& sums) {
  const int dim = kernel.dimension();
  std::vector<Box> boxes(arms.size());
  for (std::size_t s = 0; s < arms.size(); ++s) {
    arms[s].line = kernel.prepare(arms[s].segment);
    const Vec3 end = arms[s].start + arms[s].segment;
    boxes[s] = reach_box(grid, dim, arms[s].start.cwiseMin(end), arms[s].start.cwiseMax(end), kernel.reach());
  }
  return scatter(grid, boxes, threads, lists, [&](std::uint32_t s, int i, int j, int k) {
    const ContactSource& arm = arms[s];
    const double psi = kernel.line_integral(resolved_point(grid, dim, i, j, k) - arm.start, arm.line);
    if (psi == 0.0) return;
    const std::size_t g = grid.index(i, j, k);
    if (!sums.contact.empty()) add_outer(&sums.contact[9 * g], arm.force, arm.arm, psi);
    if (!sums.capillary.empty() && arm.has_capillary)
      add_outer(&sums.capillary[9 * g], arm.capillary_force, arm.arm, psi);
  });
}

void deposit_boundary(const std::vector<BoundarySource>& forces, const Kernel& kernel, const Grid& grid,
                      int threads, RowLists& lists, Sums& sums) {
  const int dim = kernel.dimension();
  std::vector<Box> boxes(forces.size());
  for (std::size_t s = 0; s < forces.size(); ++s)
    boxes[s] = reach_box(grid, dim, forces[s].point, forces[s].point, kernel.reach());
  scatter(grid, boxes, threads, lists, [&](std::uint32_t s, int i, int j, int k) {
    const double phi = kernel.value(resolved_point(grid, dim, i, j, k) - forces[s].point);
    if (phi == 0.0) return;
    double* t = sums.boundary_at(forces[s].boundary, grid.index(i, j, k));
    for (int a = 0; a < 3; ++a) t[a] += forces[s].force[a] * phi;
  });
}

}  // namespace

struct Deposition::Buffers {
  std::vector<ContactSource> arms;
  std::vector<BoundarySource> forces;
  RowLists lists;
};

Deposition::Deposition(const Kernel& kernel, const Coordinates& coordinates, const Grid& grid, int threads)
    : kernel_(kernel),
      coordinates_(coordinates),
      grid_(grid),
      threads_(team_size(threads, 0, "coarse-graining: CoarseGrainConfig::threads")),
      buffers_(std::make_unique<Buffers>()) {}
Deposition::~Deposition() = default;
Deposition::Deposition(Deposition&&) noexcept = default;

void Deposition::add(const Frame& frame, Sums& sums) {
  check_frame(frame);
  if (sums.needs & (need::mass | need::volume | need::momentum | need::momentum_flux))
    add_particles(frame, sums);
  ++sums.frames;
  if (!frame.contacts_recorded) return;
  ++sums.contact_frames;
  if (frame.contacts.size() > 0) saw_contacts_ = true;
  if (!frame.contacts.force_capillary.empty()) saw_capillary_ = true;
  if (sums.needs & (need::contact | need::capillary | need::boundary)) add_contacts(frame, sums);
}

void Deposition::add_particles(const Frame& frame, Sums& sums) const {
  const int dim = coordinates_.dimension();
  std::vector<Box> boxes(frame.size());
  std::vector<Vec3> resolved(frame.size());
  std::vector<double> volume(sums.volume.empty() ? 0 : frame.size());
  for (std::size_t p = 0; p < frame.size(); ++p) {
    if (!coordinates_.selects(frame.position[p])) continue;
    if (!volume.empty()) volume[p] = 4.0 / 3.0 * std::numbers::pi * std::pow(frame.radius[p], 3);
    resolved[p] = coordinates_.resolve_point(frame.position[p]);
    boxes[p] = reach_box(grid_, dim, resolved[p], resolved[p], kernel_.reach());
  }
  scatter(grid_, boxes, thread_count(threads_), buffers_->lists, [&](std::uint32_t p, int i, int j, int k) {
    const double phi = kernel_.value(resolved_point(grid_, dim, i, j, k) - resolved[p]);
    if (phi == 0.0) return;
    const std::size_t g = grid_.index(i, j, k);
    const double m = frame.mass[p];
    const Vec3& v = frame.velocity[p];
    if (!sums.mass.empty()) sums.mass[g] += m * phi;
    if (!sums.volume.empty()) sums.volume[g] += volume[p] * phi;
    if (!sums.momentum.empty())
      for (int a = 0; a < 3; ++a) sums.momentum[3 * g + a] += m * v[a] * phi;
    if (!sums.momentum_flux.empty()) add_tensor(&sums.momentum_flux[9 * g], v * v.transpose(), m * phi);
  });
}

void Deposition::add_contacts(const Frame& frame, Sums& sums) {
  const auto& c = frame.contacts;
  const IdIndex index(frame.id);
  const bool stresses = sums.needs & (need::contact | need::capillary);
  const bool boundaries = sums.needs & need::boundary;
  std::vector<ContactSource>& arms = buffers_->arms;
  std::vector<BoundarySource>& forces = buffers_->forces;
  arms.clear(), forces.clear();
  // One particle's side of a contact: force f on particle p, arm from p's centre to `end`.
  const auto add_arm = [&](std::size_t p, const Vec3& f, const Vec3& f_cap, const Vec3& arm) {
    if (stresses)
      arms.push_back({coordinates_.resolve_point(frame.position[p]),
                      -coordinates_.resolve_vector(arm),
                      f,
                      f_cap,
                      arm,
                      {},
                      f_cap.squaredNorm() > 0.0});
  };
  const auto add_boundary = [&](const Vec3& point, const Vec3& f, Boundary b) {
    if (boundaries) forces.push_back({coordinates_.resolve_point(point), f, b});
  };
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 f = c.force_normal[k] + c.force_tangential[k];
    const Vec3 f_cap = c.force_capillary.empty() ? Vec3::Zero() : c.force_capillary[k];
    const std::size_t i = index(c.pairs[k][0]);
    const bool in_i = coordinates_.selects(frame.position[i]);
    if (wall_id::is_wall(c.pairs[k][1])) {
      if (!in_i) continue;
      add_arm(i, f, f_cap, c.branch[k]);
      add_boundary(frame.position[i] - c.branch[k], f, boundary_of_wall(c.pairs[k][1]));
      continue;
    }
    const std::size_t j = index(c.pairs[k][1]);
    const bool in_j = coordinates_.selects(frame.position[j]);
    if (in_i && in_j) {
      add_arm(i, f, f_cap, c.branch[k]);
      continue;
    }
    if (!in_i && !in_j) continue;
    // The contact point divides the branch in the ratio of the radii.
    const double share_i = frame.radius[i] / (frame.radius[i] + frame.radius[j]);
    const Vec3 contact_point = frame.position[i] - share_i * c.branch[k];
    if (in_i) {
      add_arm(i, f, f_cap, share_i * c.branch[k]);
      add_boundary(contact_point, f, Boundary::outside);
    } else {
      add_arm(j, -f, -f_cap, -(1.0 - share_i) * c.branch[k]);
      add_boundary(contact_point, -f, Boundary::outside);
    }
  }
  line_integrals_ += deposit_arms(arms, kernel_, grid_, thread_count(threads_), buffers_->lists, sums);
  deposit_boundary(forces, kernel_, grid_, thread_count(threads_), buffers_->lists, sums);
}

}  // namespace grainbridge::coarse_grain
