#include "coralsph/output/snapshots.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace coralsph {

namespace {

struct H5Silence {
  H5Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

void check(herr_t status, const std::string& what, const std::string& path) {
  if (status < 0) throw IoError(path + ": HDF5 error while " + what);
}

class File {
 public:
  File(hid_t id, const std::string& path) : id_(id) {
    if (id < 0) throw IoError(path + ": cannot open or create the HDF5 file");
  }
  ~File() { H5Fclose(id_); }
  hid_t id() const { return id_; }

 private:
  hid_t id_;
};

template <class T>
hid_t h5_type();
template <>
hid_t h5_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t h5_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <>
hid_t h5_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }

// The rows of a dataset this process writes: all of them (one process), or
// of a collective write its runs [first, first + count) of the whole set's
// rows, ascending, with the collective transfer.
struct RowLayout {
  bool all = true;
  hsize_t rows = 0;  // the dataset's rows (all: the data's)
  std::vector<std::pair<hsize_t, hsize_t>> runs;
  hid_t transfer = H5P_DEFAULT;
};

template <class T>
void write_dataset(hid_t file, const std::string& name, const std::vector<T>& data, hsize_t cols,
                   const std::string& path, const RowLayout& layout = {}) {
  hsize_t dims[2] = {layout.all ? data.size() / cols : layout.rows, cols};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t set = H5Dcreate2(file, name.c_str(), h5_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = set < 0 ? -1 : 0;
  if (st == 0 && layout.all) {
    st = H5Dwrite(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  } else if (st == 0) {
    H5Sselect_none(space);
    for (const auto& [first, count] : layout.runs) {
      const hsize_t start[2] = {first, 0}, size[2] = {count, cols};
      if (H5Sselect_hyperslab(space, H5S_SELECT_OR, start, nullptr, size, nullptr) < 0) st = -1;
    }
    const hsize_t n = std::max<hsize_t>(data.size(), 1);
    const hid_t memory = H5Screate_simple(1, &n, nullptr);
    if (data.empty()) H5Sselect_none(memory);
    if (st == 0) st = H5Dwrite(set, h5_type<T>(), memory, space, layout.transfer, data.data());
    H5Sclose(memory);
  }
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  check(st, "writing dataset " + name, path);
}

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& name, std::size_t expect_rows, hsize_t cols,
                            const std::string& path) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw IoError(path + ": snapshot has no dataset '" + name + "'");
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  const hsize_t got_cols = rank == 2 ? dims[1] : 1;
  if (rank < 1 || got_cols != cols || (expect_rows && dims[0] != expect_rows)) {
    H5Dclose(set);
    const std::string shape = rank < 1 ? "no rows" : std::to_string(dims[0]) + " x " + std::to_string(got_cols);
    const std::string want = (expect_rows ? std::to_string(expect_rows) : std::string("N")) + " x " +
                             std::to_string(cols);
    const std::string dimension = cols > 1 && got_cols > 1 && got_cols != cols
                                      ? " (a " + std::to_string(got_cols) + "D snapshot; this is the " +
                                            std::to_string(cols) + "D program)"
                                      : "";
    throw IoError(path + ": dataset '" + name + "' has the wrong shape: " + shape + ", expected " + want + dimension);
  }
  std::vector<T> data(dims[0] * cols);
  const herr_t st = H5Dread(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  check(st, "reading dataset " + name, path);
  return data;
}

template <class T>
void write_attribute(hid_t file, const std::string& name, T value, const std::string& path) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name.c_str(), h5_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = attr < 0 ? -1 : H5Awrite(attr, h5_type<T>(), &value);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  check(st, "writing attribute " + name, path);
}

void write_string_attribute(hid_t file, const std::string& name, const std::string& value, const std::string& path) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = attr < 0 ? -1 : H5Awrite(attr, type, value.c_str());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  check(st, "writing attribute " + name, path);
}

template <class T>
T read_attribute(hid_t file, const std::string& name, const std::string& path) {
  const hid_t attr = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  if (attr < 0) throw IoError(path + ": snapshot has no attribute '" + name + "'");
  T value{};
  const herr_t st = H5Aread(attr, h5_type<T>(), &value);
  H5Aclose(attr);
  check(st, "reading attribute " + name, path);
  return value;
}

std::string read_string_attribute(hid_t file, const std::string& name, const std::string& path) {
  const hid_t attr = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  if (attr < 0) throw IoError(path + ": snapshot has no attribute '" + name + "'");
  const hid_t ftype = H5Aget_type(attr);
  const std::size_t size = H5Tget_size(ftype);
  H5Tclose(ftype);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, size);
  std::string value(size, '\0');
  const herr_t st = H5Aread(attr, type, value.data());
  H5Tclose(type);
  H5Aclose(attr);
  check(st, "reading attribute " + name, path);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

// How a field's element type is stored: the HDF5 scalar, the columns per
// particle and the XDMF number type.
template <class T>
struct Stored;
template <>
struct Stored<double> {
  using Scalar = double;
  static constexpr int columns = 1;
  static constexpr const char* xdmf_type = "Float";
  static void put(double v, Scalar* out) { *out = v; }
  static bool get(const Scalar* in, double& v) { return v = *in, true; }
};
template <>
struct Stored<Vec> {
  using Scalar = double;
  static constexpr int columns = kDimension;
  static constexpr const char* xdmf_type = "Float";
  static void put(const Vec& v, Scalar* out) {
    for (int d = 0; d < kDimension; ++d) out[d] = v[d];
  }
  static bool get(const Scalar* in, Vec& v) {
    for (int d = 0; d < kDimension; ++d) v[d] = in[d];
    return true;
  }
};
template <>
struct Stored<Kind> {
  using Scalar = std::uint8_t;
  static constexpr int columns = 1;
  static constexpr const char* xdmf_type = "UChar";
  static void put(Kind v, Scalar* out) { *out = static_cast<Scalar>(v); }
  static bool get(const Scalar* in, Kind& v) {
    if (*in > static_cast<Scalar>(Kind::outflow_buffer)) return false;  // an unknown kind
    return v = static_cast<Kind>(*in), true;
  }
};
template <>
struct Stored<std::uint64_t> {
  using Scalar = std::uint64_t;
  static constexpr int columns = 1;
  static constexpr const char* xdmf_type = "UInt";
  static void put(std::uint64_t v, Scalar* out) { *out = v; }
  static bool get(const Scalar* in, std::uint64_t& v) { return v = *in, true; }
};

// The field in the given order, as the HDF5 dataset's rows.
template <class T>
std::vector<typename Stored<T>::Scalar> stored(const std::vector<T>& field, const std::vector<std::uint32_t>& order) {
  constexpr int c = Stored<T>::columns;
  std::vector<typename Stored<T>::Scalar> out(order.size() * c);
  for (std::size_t k = 0; k < order.size(); ++k) Stored<T>::put(field[order[k]], &out[k * c]);
  return out;
}

// Every field of ParticleSet with all of the flags `with` and none of `without`.
template <class F>
void for_each_stored_field(unsigned with, unsigned without, F&& f) {
  for_each_field([&](const FieldInfo& info, auto member) {
    if ((info.flags & with) == with && !(info.flags & without)) f(info, member);
  });
}

// The snapshot's datasets and attributes into the open file: p's rows in id
// order as layout places them; of a collective write, the small
// restart_state dataset by the process that writes_state alone.
void write_contents(hid_t id, const std::string& tmp, const ParticleSet& p, const SnapshotInfo& info,
                    const std::vector<std::uint32_t>& order, const RowLayout& layout, bool writes_state) {
  for_each_stored_field(kSnapshot, 0, [&](const FieldInfo& field, auto member) {
    write_dataset(id, field.name, stored(p.*member, order), Stored<FieldElement<decltype(member)>>::columns, tmp,
                  layout);
  });
  write_attribute(id, "time", info.time, tmp);
  write_attribute<std::uint64_t>(id, "step", info.step, tmp);
  write_attribute<std::uint64_t>(id, "growth_step", info.growth_step, tmp);
  write_attribute(id, "spacing", info.spacing, tmp);
  write_attribute(id, "smoothing_length", info.smoothing_length, tmp);
  write_attribute(id, "last_dt", info.last_dt, tmp);
  write_string_attribute(id, "phase", info.phase, tmp);
  write_string_attribute(id, "case_yaml", info.case_yaml, tmp);
  write_string_attribute(id, "version", info.version, tmp);
  std::vector<double> values;
  std::string names;
  for (const auto& [name, value] : info.restart_state) {
    names += (names.empty() ? "" : ",") + name;
    values.push_back(value);
  }
  if (!values.empty()) {
    RowLayout rows = layout;
    rows.rows = values.size();
    rows.runs.clear();
    if (writes_state) rows.runs.push_back({0, values.size()});
    write_dataset(id, "restart_state", rows.all || writes_state ? values : std::vector<double>{}, 1, tmp, rows);
    write_string_attribute(id, "restart_state_names", names, tmp);
  }
  if (H5Fflush(id, H5F_SCOPE_GLOBAL) < 0) throw IoError(tmp + ": cannot flush (disk full?)");
}

void rename_into_place(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot rename the finished snapshot into place");
  }
}
}  // namespace

void write_snapshot(const std::string& path, const ParticleSet& p, const SnapshotInfo& info) {
  static H5Silence silence;
  const std::string tmp = path + ".tmp";
  const std::vector<std::uint32_t> order = index_by_id(p);
  for (std::uint32_t k : order)
    if (k >= p.size()) throw IoError(path + ": particle ids are not unique");
  try {
    File f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), tmp);
    write_contents(f.id(), tmp, p, info, order, RowLayout{}, true);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  rename_into_place(tmp, path);
}

bool collective_snapshots() {
#ifdef CORALSPH_COLLECTIVE_HDF5
  return true;
#else
  return false;
#endif
}

#ifdef CORALSPH_COLLECTIVE_HDF5
namespace {
// This rank's rows of the whole set in id order, as ascending runs.
RowLayout rows_of(const ParticleSet& own, const std::vector<std::uint32_t>& order, const Communicator& comm,
                  const std::string& path) {
  std::vector<std::uint64_t> ids(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) ids[k] = own.id[order[k]];
  std::vector<std::uint64_t> total{ids.size()};
  sum_over_ranks(comm, total);
  RowLayout layout;
  layout.all = false;
  layout.rows = total[0];
  bool unique = true;
  const std::vector<std::uint64_t> rows = places_in_id_order(comm, ids, unique);
  if (!unique) throw IoError(path + ": particle ids are not unique");
  for (const std::uint64_t row : rows) {
    if (!layout.runs.empty() && layout.runs.back().first + layout.runs.back().second == row) ++layout.runs.back().second;
    else layout.runs.push_back({row, 1});
  }
  return layout;
}
}  // namespace

void write_snapshot_collective(const std::string& path, const ParticleSet& own, const SnapshotInfo& info,
                               const Communicator& comm) {
  static H5Silence silence;
  const std::string tmp = path + ".tmp";
  const std::vector<std::uint32_t> order = index_by_id(own);
  RowLayout layout = rows_of(own, order, comm, path);
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS), transfer = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_fapl_mpio(access, MPI_COMM_WORLD, MPI_INFO_NULL);  // the run's processes (parallel/communicator.hpp: world)
  H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);
  layout.transfer = transfer;
  try {
    File f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), tmp);
    write_contents(f.id(), tmp, own, info, order, layout, comm.root());
  } catch (...) {
    H5Pclose(access);
    H5Pclose(transfer);
    if (comm.root()) std::remove(tmp.c_str());
    throw;
  }
  H5Pclose(access);
  H5Pclose(transfer);
  barrier(comm);  // every rank has closed the file
  if (comm.root()) rename_into_place(tmp, path);
}
#else
void write_snapshot_collective(const std::string&, const ParticleSet&, const SnapshotInfo&, const Communicator&) {
  throw std::logic_error("write_snapshot_collective: this build has no parallel HDF5");
}
#endif

ParticleSet read_snapshot(const std::string& path, SnapshotInfo& info, bool read_particles) {
  static H5Silence silence;
  File f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path);
  const hid_t id = f.id();
  ParticleSet p;
  std::size_t n = 0;  // the rows of the first field (position); every other field has as many
  if (read_particles) for_each_field([&](const FieldInfo& field, auto member) {
    auto& out = p.*member;
    using T = FieldElement<decltype(member)>;
    constexpr int c = Stored<T>::columns;
    if (!(field.flags & kSnapshot) || ((field.flags & kOptional) && H5Lexists(id, field.name, H5P_DEFAULT) <= 0)) {
      out.assign(n, field_fill(out, field));
      return;
    }
    const auto data = read_dataset<typename Stored<T>::Scalar>(id, field.name, n, c, path);
    out.resize(data.size() / c);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!Stored<T>::get(&data[i * c], out[i]))
        throw IoError(path + ": dataset '" + field.name + "' holds an unknown " + field.name);
    if (n == 0) n = out.size();
  });
  info.time = read_attribute<double>(id, "time", path);
  info.step = read_attribute<std::uint64_t>(id, "step", path);
  info.growth_step = read_attribute<std::uint64_t>(id, "growth_step", path);
  info.spacing = read_attribute<double>(id, "spacing", path);
  info.smoothing_length = read_attribute<double>(id, "smoothing_length", path);
  info.last_dt = read_attribute<double>(id, "last_dt", path);
  info.phase = read_string_attribute(id, "phase", path);
  info.case_yaml = read_string_attribute(id, "case_yaml", path);
  info.version = read_string_attribute(id, "version", path);
  info.restart_state.clear();
  if (H5Aexists(id, "restart_state_names") > 0) {
    const std::string names = read_string_attribute(id, "restart_state_names", path);
    const std::vector<double> values = read_dataset<double>(id, "restart_state", 0, 1, path);
    std::stringstream ss(names);
    std::size_t k = 0;
    for (std::string name; std::getline(ss, name, ',') && k < values.size(); ++k)
      info.restart_state.emplace_back(name, values[k]);
  }
  return p;
}

SnapshotHeader read_snapshot_header(const std::string& path) {
  static H5Silence silence;
  File f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path);
  SnapshotHeader h;
  h.time = read_attribute<double>(f.id(), "time", path);
  const hid_t set = H5Dopen2(f.id(), "id", H5P_DEFAULT);
  if (set < 0) throw IoError(path + ": snapshot has no dataset 'id'");
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(set);
  if (rank < 1) throw IoError(path + ": dataset 'id' has the wrong shape");
  h.particles = static_cast<std::size_t>(dims[0]);
  return h;
}

namespace {
// One field of one snapshot in the XDMF index.
template <class T>
std::string xdmf_item(const XdmfEntry& e, const char* name) {
  const std::string n = std::to_string(e.particles);
  const int columns = Stored<T>::columns;
  return "     <DataItem Dimensions=\"" + (columns == 1 ? n : n + " " + std::to_string(columns)) +
         "\" NumberType=\"" + Stored<T>::xdmf_type + "\" Precision=\"" +
         std::to_string(sizeof(typename Stored<T>::Scalar)) + "\" Format=\"HDF\">" + e.file + ":/" + name +
         "</DataItem>\n";
}
}  // namespace

void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw IoError(tmp + ": cannot write the XDMF index");
    out << std::setprecision(17);
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
        << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const XdmfEntry& e : entries) {
      const std::string n = std::to_string(e.particles);
      out << "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"" << e.time << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
      // The geometry, then every other field but the restart state as an attribute.
      for_each_stored_field(kSnapshot | kGeometry, 0, [&](const FieldInfo& field, auto member) {
        out << "    <Geometry GeometryType=\"" << (kDimension == 3 ? "XYZ" : "XY") << "\">\n"
            << xdmf_item<FieldElement<decltype(member)>>(e, field.name) << "    </Geometry>\n";
      });
      for_each_stored_field(kSnapshot, kGeometry | kRestart, [&](const FieldInfo& field, auto member) {
        using T = FieldElement<decltype(member)>;
        out << "    <Attribute Name=\"" << field.name << "\" AttributeType=\""
            << (Stored<T>::columns == 1 ? "Scalar" : "Vector") << "\" Center=\"Node\">\n"
            << xdmf_item<T>(e, field.name) << "    </Attribute>\n";
      });
      out << "   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
    out.flush();
    if (!out) throw IoError(tmp + ": failed writing the XDMF index (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw IoError(path + ": cannot rename the XDMF index into place");
}

namespace {
const double* find_state(const SnapshotInfo& info, const std::string& name) {
  for (const auto& [n, v] : info.restart_state)
    if (n == name) return &v;
  return nullptr;
}
}  // namespace

double SnapshotInfo::state_or(const std::string& name, double fallback) const {
  const double* v = find_state(*this, name);
  return v ? *v : fallback;
}

double SnapshotInfo::state(const std::string& name) const {
  const double* v = find_state(*this, name);
  if (!v) throw IoError("snapshot has no restart state '" + name + "' (written by an older coralsph?)");
  return *v;
}

std::vector<std::string> snapshot_files(const std::string& output_dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(output_dir) / "snapshots", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("snapshot_", 0) == 0 && e.path().extension() == ".h5") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string snapshot_name(std::size_t index) {
  std::ostringstream s;
  s << "snapshots/snapshot_" << std::setw(6) << std::setfill('0') << index << ".h5";
  return s.str();
}

}  // namespace coralsph
