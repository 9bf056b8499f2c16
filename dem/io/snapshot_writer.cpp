// snapshots.h5 written in HDF5 SWMR mode: the library then orders its metadata writes so that the
// file on disk is valid at every moment, which is what makes a SIGKILL during a write harmless.
// A frame counts once its commit step is written, after all its other data is flushed and synced.
#include "dem/io/snapshot_writer.hpp"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <map>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/snapshot_layout.hpp"

namespace grainbridge::dem {

namespace layout = snapshot_layout;
namespace fs = std::filesystem;
using h5::Dims;
using h5::Handle;

namespace {

constexpr hsize_t series_chunk = 1024;         // rows of the small per-frame datasets
constexpr hsize_t contact_chunk = 16384;       // contact rows per chunk
constexpr hsize_t max_particle_chunk = 65536;  // particles per chunk of a value dataset
constexpr unsigned deflate_level = 1;          // fast: snapshots are written during the run

// The chunk extent of a dataset dimension of n rows (value datasets: particles per chunk).
hsize_t chunk_extent(hsize_t n) { return std::clamp<hsize_t>(n, 1, max_particle_chunk); }

Handle latest_format_fapl() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);  // required by SWMR
  return fapl;
}

template <class T>
void create_series(hid_t file, const std::string& name, const Dims& inner, hsize_t chunk_rows, bool compress,
                   T fill) {
  Dims dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (hsize_t n : inner) {
    dims.push_back(n);
    max_dims.push_back(n);
    chunk.push_back(chunk_extent(n));
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data());
  H5Pset_fill_value(dcpl.id(), h5::native_type<T>(), &fill);
  if (compress) {
    H5Pset_shuffle(dcpl.id());
    H5Pset_deflate(dcpl.id(), deflate_level);
  }
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle d(
      H5Dcreate2(file, name.c_str(), h5::native_type<T>(), space.id(), lcpl.id(), dcpl.id(), H5P_DEFAULT),
      H5Dclose);
  if (!d.valid()) throw RunError("snapshots: cannot create dataset '" + name + "'");
}

// GRAINBRIDGE_SNAPSHOT_FSYNC=0 skips the fsyncs: frames still survive a killed process (the kernel
// holds the written pages) but not a power cut. For tests and throwaway runs on slow disks.
bool fsync_wanted() {
  const char* setting = std::getenv("GRAINBRIDGE_SNAPSHOT_FSYNC");
  return !(setting && std::string(setting) == "0");
}

void fsync_file(hid_t file) {
  if (!fsync_wanted()) return;
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle) ::fsync(*static_cast<int*>(handle));
}

std::vector<double> flatten(const std::vector<Vec3>& vectors) {
  std::vector<double> out;
  out.reserve(3 * vectors.size());
  for (const Vec3& v : vectors) out.insert(out.end(), {v.x(), v.y(), v.z()});
  return out;
}

// One chunk of a frame's values, stored as HDF5's shuffle filter and then its deflate filter would
// store it (byte b of element e goes to b * n + e), except that deflate looks for runs only
// (Z_RLE): on shuffled doubles that is 2.4 times faster than level 1's matching, for a chunk 1 %
// larger (docs/snapshot-format.md, "Storage"). Every inflate reads it.
std::vector<std::uint8_t> shuffled_and_deflated(const std::vector<std::uint8_t>& raw,
                                                std::size_t element_size) {
  const std::size_t n = raw.size() / element_size;
  std::vector<std::uint8_t> shuffled(raw.size());
  for (std::size_t e = 0; e < n; ++e)
    for (std::size_t b = 0; b < element_size; ++b) shuffled[b * n + e] = raw[e * element_size + b];
  z_stream z{};
  if (deflateInit2(&z, deflate_level, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK)
    throw RunError("snapshots: cannot start deflate (out of memory?)");
  std::vector<std::uint8_t> stored(deflateBound(&z, static_cast<uLong>(shuffled.size())));
  z.next_in = shuffled.data();
  z.avail_in = static_cast<uInt>(shuffled.size());
  z.next_out = stored.data();
  z.avail_out = static_cast<uInt>(stored.size());
  const int status = deflate(&z, Z_FINISH);
  deflateEnd(&z);
  if (status != Z_STREAM_END) throw RunError("snapshots: deflate failed");
  stored.resize(z.total_out);
  return stored;
}

// A value dataset's rows of one frame: `particles` rows of `width` elements of `element_size` bytes
// in id order, cut into chunks of `chunk_particles` rows, the last padded with `fill`.
struct FrameValues {
  std::string dataset;
  hid_t type;  // the HDF5 native type of an element
  const void* rows;
  std::size_t element_size, width;
  std::vector<std::uint8_t> fill;  // one element
};

struct StoredChunk {
  std::size_t values;  // index into the frame's FrameValues
  hsize_t first_particle;
  std::vector<std::uint8_t> bytes;
};

std::vector<std::uint8_t> raw_chunk(const FrameValues& v, hsize_t first, hsize_t chunk_particles,
                                    hsize_t particles) {
  const std::size_t row_bytes = v.width * v.element_size;
  std::vector<std::uint8_t> raw(chunk_particles * row_bytes);
  const hsize_t filled = std::min(chunk_particles, particles - first);
  std::memcpy(raw.data(), static_cast<const std::uint8_t*>(v.rows) + first * row_bytes, filled * row_bytes);
  for (std::size_t at = filled * row_bytes; at < raw.size(); at += v.element_size)
    std::memcpy(raw.data() + at, v.fill.data(), v.element_size);
  return raw;
}

// Every chunk of the frame's values, compressed on all threads: the deflate is most of a frame's
// cost, and each chunk is compressed alone, so the bytes do not depend on the thread count.
std::vector<StoredChunk> compress_frame(const std::vector<FrameValues>& values, hsize_t particles) {
  const hsize_t chunk_particles = chunk_extent(particles);
  std::vector<StoredChunk> chunks;
  for (std::size_t k = 0; k < values.size(); ++k)
    for (hsize_t first = 0; first < particles; first += chunk_particles) chunks.push_back({k, first, {}});
  const auto count = static_cast<std::ptrdiff_t>(chunks.size());
  bool failed = false;
#pragma omp parallel for schedule(dynamic, 1) reduction(|| : failed)
  for (std::ptrdiff_t c = 0; c < count; ++c) {
    StoredChunk& chunk = chunks[static_cast<std::size_t>(c)];
    const FrameValues& v = values[chunk.values];
    try {
      chunk.bytes = shuffled_and_deflated(raw_chunk(v, chunk.first_particle, chunk_particles, particles),
                                          v.element_size);
    } catch (...) {  // nothing may leave an OpenMP region
      failed = true;
    }
  }
  if (failed) throw RunError("snapshots: deflate failed (out of memory?)");
  return chunks;
}

// The dataset stores its chunks as compress_frame makes them: shuffle then deflate, a frame per
// chunk of chunk_extent(particles) rows. A file from before (raw values, other chunks) is
// continued through HDF5's own write path instead.
bool stores_frame_chunks(hid_t dataset, hsize_t particles) {
  Handle dcpl(H5Dget_create_plist(dataset), H5Pclose);
  if (H5Pget_layout(dcpl.id()) != H5D_CHUNKED || H5Pget_nfilters(dcpl.id()) != 2) return false;
  auto filter = [&](unsigned k) {
    unsigned flags = 0;
    std::size_t values = 0;
    return H5Pget_filter2(dcpl.id(), k, &flags, &values, nullptr, 0, nullptr, nullptr);
  };
  if (filter(0) != H5Z_FILTER_SHUFFLE || filter(1) != H5Z_FILTER_DEFLATE) return false;
  hsize_t chunk[3] = {0, 0, 0};
  const int rank = H5Pget_chunk(dcpl.id(), 3, chunk);
  return rank >= 2 && chunk[0] == 1 && chunk[1] == chunk_extent(particles);
}

template <class T>
FrameValues frame_values(const std::string& field, const void* rows, std::size_t width, T fill) {
  FrameValues v{layout::value(field),
                h5::native_type<T>(),
                rows,
                sizeof(T),
                width,
                std::vector<std::uint8_t>(sizeof(T))};
  std::memcpy(v.fill.data(), &fill, sizeof(T));
  return v;
}

template <class T>
FrameValues frame_values(const std::string& field, const std::vector<T>& rows, T fill) {
  return frame_values(field, rows.data(), 1, fill);
}

FrameValues frame_values(const std::string& field, const std::vector<Vec3>& rows) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "a Vec3 is three packed doubles");
  return frame_values(field, rows.data(), 3, 0.0);
}

}  // namespace

struct SnapshotWriter::Impl {
  fs::path path;
  std::string scene_toml, origin_scene_toml;
  Handle file;
  std::map<std::string, Handle> datasets;
  std::size_t frames = 0;
  hsize_t particles = 0;
  hsize_t contact_rows = 0;

  bool resuming = false;
  std::optional<double> last_kept_time;

  void plan_resume(std::int64_t resume_after_step);
  void publish(const Frame& first);
  void copy_kept_frames(hid_t out);
  void resize(const std::string& name, hsize_t rows);
  void create_layout(const Frame& first);
  hid_t dataset(const std::string& name);
  std::map<std::string, bool> frame_chunks;  // per value dataset: stores_frame_chunks
  hsize_t extend(const std::string& name, hsize_t rows);
  void append_rows(const std::string& name, hid_t type, const void* data, hsize_t rows);
  template <class T>
  void append(const std::string& name, const T* data, hsize_t rows) {
    append_rows(name, h5::native_type<T>(), data, rows);
  }
  void write_particles(const Frame& frame);
  void write_values(const std::vector<FrameValues>& values);
  void write_contacts(const Frame& frame);
  void write_time_stamps(const Frame& frame, bool commit);
  void sync();
  void fail(const std::string& what) const { throw RunError(path.string() + ": " + what); }
};

hid_t SnapshotWriter::Impl::dataset(const std::string& name) {
  auto it = datasets.find(name);
  if (it == datasets.end()) {
    Handle d(H5Dopen2(file.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.valid()) fail("no dataset '" + name + "'");
    it = datasets.emplace(name, std::move(d)).first;
  }
  return it->second.id();
}

// Grows the dataset by `rows` rows; returns the first new one.
hsize_t SnapshotWriter::Impl::extend(const std::string& name, hsize_t rows) {
  const hid_t d = dataset(name);
  Handle space(H5Dget_space(d), H5Sclose);
  Dims dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.id())));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  const hsize_t first = dims[0];
  dims[0] = first + rows;
  if (H5Dset_extent(d, dims.data()) < 0) fail("cannot extend '" + name + "'");
  return first;
}

void SnapshotWriter::Impl::append_rows(const std::string& name, hid_t type, const void* data, hsize_t rows) {
  const hsize_t first = extend(name, rows);
  if (rows == 0) return;
  const hid_t d = dataset(name);
  Handle file_space(H5Dget_space(d), H5Sclose);
  Dims dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(file_space.id())));
  H5Sget_simple_extent_dims(file_space.id(), dims.data(), nullptr);
  Dims start(dims.size(), 0), count = dims;
  start[0] = first;
  count[0] = rows;
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(d, type, mem_space.id(), file_space.id(), H5P_DEFAULT, data) < 0)
    fail("cannot write '" + name + "' (disk full?)");
}

void SnapshotWriter::Impl::create_layout(const Frame& first) {
  particles = first.size();
  const hid_t f = file.id();
  auto add_field = [&](const std::string& field, const Dims& inner, auto fill) {
    create_series(f, layout::value(field), inner, 1, true, fill);
    create_series<double>(f, layout::time(field), {}, series_chunk, false, -1.0);
    create_series<std::int64_t>(f, layout::step(field), {}, series_chunk, false, -1);
  };
  for (const auto& field : layout::vector_fields) add_field(field, {particles, 3}, 0.0);
  add_field("radius", {particles}, 0.0);
  add_field("mass", {particles}, 0.0);
  add_field("id", {particles}, std::int64_t{-1});
  // Contact tables are not compressed: a frame's rows end part-way into a chunk, and a compressed
  // chunk that grows is compressed again and written elsewhere at every frame. On the soft
  // cross-code drum (61 frames) that made the file larger than raw (75.7 against 66.2 MB with
  // raw contacts) and cost 12 % of the run's speed on 2 threads (docs/snapshot-format.md).
  constexpr bool compress_contacts = false;
  create_series<std::int64_t>(f, layout::contact_pairs, {2}, contact_chunk, compress_contacts, 0);
  for (const auto& name : layout::contact_vectors)
    create_series<double>(f, layout::contact_vector(name), {3}, contact_chunk, compress_contacts, 0.0);
  create_series<std::uint8_t>(f, layout::contact_bridge, {}, contact_chunk, compress_contacts, 0);
  create_series<std::int64_t>(f, layout::contact_frame_start, {}, series_chunk, false, -1);
  create_series<std::int64_t>(f, layout::contact_frame_count, {}, series_chunk, false, -1);
  create_series<std::uint8_t>(f, layout::contact_recorded, {}, series_chunk, false, 0);
}

void SnapshotWriter::Impl::sync() {
  if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush (disk full?)");
  fsync_file(file.id());
}

void SnapshotWriter::Impl::write_particles(const Frame& frame) {
  const std::vector<Vec3>* vectors[] = {&frame.position, &frame.velocity, &frame.angular_velocity,
                                        &frame.force};
  for (std::size_t k = 0; k < layout::vector_fields.size(); ++k)
    if (vectors[k]->size() != frame.size())
      fail(layout::vector_fields[k] + " has the wrong number of particles");
  if (frame.radius.size() != frame.size() || frame.mass.size() != frame.size())
    fail("radius or mass has the wrong number of particles");
  std::optional<Frame> sorted;  // a copy only for a frame not yet in id order
  if (!std::is_sorted(frame.id.begin(), frame.id.end())) sorted = in_id_order(frame);
  const Frame& f = sorted ? *sorted : frame;
  write_values({frame_values(layout::vector_fields[0], f.position),
                frame_values(layout::vector_fields[1], f.velocity),
                frame_values(layout::vector_fields[2], f.angular_velocity),
                frame_values(layout::vector_fields[3], f.force), frame_values("radius", f.radius, 0.0),
                frame_values("mass", f.mass, 0.0), frame_values("id", f.id, std::int64_t{-1})});
}

// One new row of each value dataset, its chunks compressed here and written as they are stored
// (H5Dwrite_chunk), so that HDF5 has no chunk left to compress when the frame is flushed; a
// dataset of an older layout (stores_frame_chunks false) gets its row through H5Dwrite.
void SnapshotWriter::Impl::write_values(const std::vector<FrameValues>& values) {
  std::vector<FrameValues> direct;
  std::vector<hsize_t> row;
  for (const FrameValues& v : values) {
    auto known = frame_chunks.find(v.dataset);
    if (known == frame_chunks.end())
      known = frame_chunks.emplace(v.dataset, stores_frame_chunks(dataset(v.dataset), particles)).first;
    if (known->second) {
      direct.push_back(v);
      row.push_back(extend(v.dataset, 1));
    } else {
      append_rows(v.dataset, v.type, v.rows, 1);
    }
  }
  for (const StoredChunk& chunk : compress_frame(direct, particles)) {
    const FrameValues& v = direct[chunk.values];
    const hsize_t offset[3] = {row[chunk.values], chunk.first_particle, 0};
    if (H5Dwrite_chunk(dataset(v.dataset), H5P_DEFAULT, 0, offset, chunk.bytes.size(), chunk.bytes.data()) <
        0)
      fail("cannot write '" + v.dataset + "' (disk full?)");
  }
}

void SnapshotWriter::Impl::write_contacts(const Frame& frame) {
  const FrameContacts& c = frame.contacts;
  const hsize_t m = c.size();
  if (c.branch.size() != m || c.force_normal.size() != m || c.force_tangential.size() != m ||
      c.bridge.size() != m)
    fail("contact arrays of different lengths");
  std::vector<std::int64_t> pairs;
  pairs.reserve(2 * m);
  for (const auto& p : c.pairs) pairs.insert(pairs.end(), {p[0], p[1]});
  append(layout::contact_pairs, pairs.data(), m);
  append(layout::contact_vector("branch"), flatten(c.branch).data(), m);
  append(layout::contact_vector("force_normal"), flatten(c.force_normal).data(), m);
  append(layout::contact_vector("force_tangential"), flatten(c.force_tangential).data(), m);
  // Dry contacts have no capillary part. Their rows are left unwritten: they read as the fill
  // value, zero, so the table has one shape for all runs, and take no space on disk.
  if (!c.force_capillary.empty() && c.force_capillary.size() != m)
    fail("contact arrays of different lengths");
  const bool capillary =  // any bit set: a -0 is stored as it is
      std::any_of(c.force_capillary.begin(), c.force_capillary.end(), [](const Vec3& f) {
        return std::bit_cast<std::uint64_t>(f.x()) | std::bit_cast<std::uint64_t>(f.y()) |
               std::bit_cast<std::uint64_t>(f.z());
      });
  if (capillary)
    append(layout::contact_vector("force_capillary"), flatten(c.force_capillary).data(), m);
  else
    extend(layout::contact_vector("force_capillary"), m);
  append(layout::contact_bridge, c.bridge.data(), m);
  const auto start = static_cast<std::int64_t>(contact_rows), count = static_cast<std::int64_t>(m);
  append(layout::contact_frame_start, &start, 1);
  append(layout::contact_frame_count, &count, 1);
  const std::uint8_t recorded = frame.contacts_recorded ? 1 : 0;
  append(layout::contact_recorded, &recorded, 1);
  contact_rows += m;
}

void SnapshotWriter::Impl::write_time_stamps(const Frame& frame, bool commit) {
  auto stamp = [&](const std::string& field) {
    append(layout::time(field), &frame.time, 1);
    if (layout::step(field) != layout::commit_step) append(layout::step(field), &frame.step, 1);
  };
  if (commit) {
    append(layout::commit_step, &frame.step, 1);
    return;
  }
  for (const auto& field : layout::vector_fields) stamp(field);
  for (const auto& field : layout::scalar_fields) stamp(field);
}

void SnapshotWriter::Impl::plan_resume(std::int64_t resume_after_step) {
  const h5::Location existing = layout::open_snapshots(path);
  const std::size_t committed = layout::committed_frames(existing);
  std::size_t keep = 0;
  if (committed > 0) {
    const auto steps = existing.read_rows<std::int64_t>(layout::commit_step, 0, committed).data;
    while (keep < committed && (resume_after_step < 0 || steps[keep] <= resume_after_step)) ++keep;
  }
  if (keep > 0) {
    contact_rows = static_cast<hsize_t>(
        existing.read_rows<std::int64_t>(layout::contact_frame_start, keep - 1, 1).data[0] +
        existing.read_rows<std::int64_t>(layout::contact_frame_count, keep - 1, 1).data[0]);
    particles = existing.shape(layout::value("id")).at(1);
    last_kept_time = existing.read_rows<double>(layout::time("position"), keep - 1, 1).data.at(0);
  }
  frames = keep;
  resuming = keep > 0;
}

void SnapshotWriter::Impl::copy_kept_frames(hid_t out) {
  // A killed writer leaves its mark in the file and HDF5 1.10 then refuses to reopen it for
  // writing, so the kept frames are copied into the new file and the rest cut off.
  const h5::Location existing = layout::open_snapshots(path);
  for (const std::string& group : {std::string("/particles"), layout::contacts})
    if (H5Ocopy(existing.id(), group.c_str(), out, group.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
      fail("cannot copy '" + group + "' for the restart");
  if (!existing.exists(layout::contact_recorded)) {  // written before frames could skip contacts
    create_series<std::uint8_t>(out, layout::contact_recorded, {}, series_chunk, false, 0);
    const std::vector<std::uint8_t> all(frames, 1);
    append(layout::contact_recorded, all.data(), frames);
  }
  for (const auto& name : layout::frame_series()) resize(name, frames);
  for (const auto& name : layout::contact_series()) resize(name, contact_rows);
}

void SnapshotWriter::Impl::resize(const std::string& name, hsize_t rows) {
  const hid_t d = dataset(name);
  Handle space(H5Dget_space(d), H5Sclose);
  Dims dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.id())));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  dims[0] = rows;
  if (H5Dset_extent(d, dims.data()) < 0) fail("cannot resize '" + name + "'");
}

void SnapshotWriter::Impl::publish(const Frame& first) {
  // Everything up to the switch to SWMR happens in a temporary file: the old file (if any) stays
  // untouched until the new one is valid and replaces it by rename.
  const fs::path tmp = path.string() + ".tmp";
  file = Handle(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, latest_format_fapl().id()), H5Fclose);
  if (!file.valid()) fail("cannot create '" + tmp.string() + "' (directory missing or not writable?)");
  if (resuming) {
    copy_kept_frames(file.id());
  } else {
    create_layout(first);
  }
  {
    const h5::Location root(Handle(H5Gopen2(file.id(), "/", H5P_DEFAULT), H5Gclose), tmp.string(), "/");
    const h5::Location h5md = root.require_group(layout::h5md);
    h5md.set_attribute("version", layout::format_version);
    h5md.set_attribute("creator", layout::creator);
    const h5::Location parameters = root.require_group(layout::parameters);
    parameters.set_attribute(layout::scene_attribute, scene_toml);
    parameters.set_attribute(layout::origin_scene_attribute, origin_scene_toml);
  }
  datasets.clear();  // SWMR wants the objects closed while it switches
  if (H5Fstart_swmr_write(file.id()) < 0) fail("cannot switch to SWMR writing");
  fsync_file(file.id());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {  // e.g. a directory of that name: the run ends, and leaves no half-made file behind
    const std::string why = ec.message();
    file = Handle();
    fs::remove(tmp, ec);
    fail("cannot move the new file into place (" + why + ")");
  }
  sync_path(path.parent_path().empty() ? fs::path(".") : path.parent_path());
}

SnapshotWriter::SnapshotWriter(const fs::path& path, const std::string& resolved_scene_toml, bool append,
                               std::int64_t resume_after_step, const std::string& origin_scene_toml)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->scene_toml = resolved_scene_toml;
  impl_->origin_scene_toml = origin_scene_toml.empty() ? resolved_scene_toml : origin_scene_toml;
  if (append && fs::exists(path)) impl_->plan_resume(resume_after_step);
}

SnapshotWriter::~SnapshotWriter() = default;

std::size_t SnapshotWriter::frames() const { return impl_->frames; }

std::optional<double> SnapshotWriter::last_kept_time() const { return impl_->last_kept_time; }

void SnapshotWriter::write(const Frame& frame) {
  Impl& w = *impl_;
  if (!w.file.valid()) w.publish(frame);
  if (frame.size() != w.particles)
    w.fail("a snapshot holds a fixed number of particles: " + std::to_string(w.particles) + " expected, " +
           std::to_string(frame.size()) + " given");
  if (!frame.contacts_recorded && frame.contacts.size() > 0)
    w.fail("a frame whose contacts are not recorded holds contacts");
  w.write_particles(frame);
  w.write_contacts(frame);
  w.write_time_stamps(frame, false);
  w.sync();  // everything of the frame is on disk before the commit says so
  w.write_time_stamps(frame, true);
  w.sync();
  ++w.frames;
}

}  // namespace grainbridge::dem
