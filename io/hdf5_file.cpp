#include "io/hdf5_file.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace forcechain::io {

static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is 64-bit since HDF5 1.10");

namespace {

/// Closes an HDF5 handle with its own close function at scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The library's own error stack printing would write to stderr behind the user's back; our
// exceptions carry the message instead.
void silence_hdf5() {
  static const bool once = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

template <class T>
hid_t memory_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, int>)
    return H5T_NATIVE_INT;
  else if constexpr (std::is_same_v<T, long long>)
    return H5T_NATIVE_LLONG;
  else
    static_assert(!sizeof(T), "unsupported dataset type");
}

template <class T>
hid_t file_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_IEEE_F64LE;
  else if constexpr (std::is_same_v<T, int>)
    return H5T_STD_I32LE;
  else
    return H5T_STD_I64LE;
}

/// h5py's bool: enum {FALSE = 0, TRUE = 1} over int8.
hid_t make_bool_type() {
  hid_t type = H5Tenum_create(H5T_NATIVE_INT8);
  signed char value = 0;
  H5Tenum_insert(type, "FALSE", &value);
  value = 1;
  H5Tenum_insert(type, "TRUE", &value);
  return type;
}

hid_t make_string_type() {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  return type;
}

std::vector<std::string> split_path(const std::string& object) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : object) {
    if (c == '/') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) parts.push_back(part);
  return parts;
}

Handle link_create_plist() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

}  // namespace

template <class T>
std::size_t Array<T>::cols() const {
  if (shape.size() <= 1) return 1;
  return std::accumulate(shape.begin() + 1, shape.end(), std::size_t{1}, std::multiplies<>());
}

H5File::H5File(std::int64_t id, std::string path, bool writable)
    : id_(id), path_(std::move(path)), writable_(writable) {}

H5File::H5File(H5File&& other) noexcept
    : id_(other.id_), path_(std::move(other.path_)), writable_(other.writable_) {
  other.id_ = -1;
}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    close();
    id_ = other.id_;
    path_ = std::move(other.path_);
    writable_ = other.writable_;
    other.id_ = -1;
  }
  return *this;
}

H5File::~H5File() { close(); }

void H5File::close() noexcept {
  if (id_ < 0) return;
  H5Fclose(id_);
  id_ = -1;
  // Not committed: the data is incomplete, remove it so nothing looks finished.
  if (writable_) std::remove(partial_path(path_).c_str());
}

H5File H5File::create(const std::string& path) {
  silence_hdf5();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Strong close: H5Fclose closes every object still open, so commit() renames a whole file.
  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
  const std::string partial = partial_path(path);
  const hid_t id = H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  require_input(id >= 0, "cannot create the HDF5 file " + partial +
                             ": expected an existing, writable directory (and the file not open "
                             "in another process)");
  return H5File(id, path, true);
}

H5File H5File::open_read(const std::string& path) {
  silence_hdf5();
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw InputError(path + ": no such file (expected an HDF5 results file)");
  }
  require_input(H5Fis_hdf5(path.c_str()) > 0, path + ": not an HDF5 file");
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  require_input(id >= 0, path + ": cannot open the HDF5 file for reading");
  return H5File(id, path, false);
}

void H5File::commit() {
  if (!writable_ || id_ < 0)
    throw std::logic_error(path_ + ": commit() on a file not being written");
  const herr_t status = H5Fclose(id_);
  id_ = -1;
  if (status < 0) {
    std::remove(partial_path(path_).c_str());
    throw std::runtime_error("closing the HDF5 file " + partial_path(path_) + " failed");
  }
  writable_ = false;
  commit_file(path_);
}

bool H5File::exists(const std::string& object) const {
  // H5Lexists fails (rather than answering false) when an intermediate group is missing, so
  // walk the path one link at a time.
  std::string prefix;
  for (const auto& part : split_path(object)) {
    prefix += "/" + part;
    if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (H5Oexists_by_name(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

std::vector<std::string> H5File::members(const std::string& group) const {
  std::vector<std::string> names;
  if (!exists(group)) return names;
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(path_ + ": " + group + " is not a group");
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) continue;
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(size));
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

void H5File::create_group(const std::string& group) {
  if (exists(group)) return;
  Handle lcpl = link_create_plist();
  Handle g(H5Gcreate2(id_, group.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw std::runtime_error(partial_path(path_) + ": cannot create group " + group);
}

template <class T>
void H5File::write(const std::string& dataset, const std::vector<T>& values, std::size_t rows,
                   std::size_t cols, const std::string& units) {
  if (cols == 1)
    write(dataset, values, std::vector<std::size_t>{rows}, units);
  else
    write(dataset, values, std::vector<std::size_t>{rows, cols}, units);
}

template <class T>
void H5File::write(const std::string& dataset, const std::vector<T>& values,
                   const std::vector<std::size_t>& shape, const std::string& units) {
  const std::size_t count =
      std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
  if (count != values.size())
    throw std::invalid_argument(path_ + ": " + dataset + " has " + std::to_string(values.size()) +
                                " values for a shape of " + std::to_string(count));
  const std::string where = partial_path(path_) + ": cannot write dataset " + dataset;
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // Large integer arrays (lattices of 10^6 nodes) are chunked by rows and deflated: node
  // phases, kinds and bond nodes compress by an order of magnitude. Floating-point arrays stay
  // contiguous and raw: deflate saved 30 % of them at 25 times the write time (bench/README.md,
  // "Output"). Small arrays stay contiguous.
  if (std::is_integral_v<T> && count >= 4096 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    std::vector<hsize_t> chunk = dims;
    const std::size_t row_size = count / shape[0];
    chunk[0] = std::max<hsize_t>(
        1, std::min<hsize_t>(dims[0], 65536 / std::max<std::size_t>(1, row_size)));
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 4);
  }
  if (exists(dataset)) H5Ldelete(id_, dataset.c_str(), H5P_DEFAULT);
  Handle lcpl = link_create_plist();
  Handle ds(H5Dcreate2(id_, dataset.c_str(), file_type<T>(), space, lcpl, dcpl, H5P_DEFAULT),
            H5Dclose);
  if (!ds.valid()) throw std::runtime_error(where);
  if (count > 0 && H5Dwrite(ds, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error(where);
  write_attribute(dataset, "units", units);
}

namespace {

/// Opens an object for attribute access; writes replace an existing attribute.
Handle open_object(hid_t file, const std::string& object, const std::string& what) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) throw InputError(what + ": no object " + object);
  return obj;
}

void write_attribute_raw(hid_t file, const std::string& file_name, const std::string& object,
                         const std::string& name, hid_t type, hid_t space, const void* data,
                         hid_t mem_type) {
  const std::string where = file_name + ": cannot write attribute " + name + " on " + object;
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) throw std::runtime_error(where + " (no such object)");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr, mem_type, data) < 0) throw std::runtime_error(where);
}

}  // namespace

void H5File::write_attribute(const std::string& object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute_raw(id_, partial_path(path_), object, name, H5T_IEEE_F64LE, space, &value,
                      H5T_NATIVE_DOUBLE);
}

void H5File::write_attribute(const std::string& object, const std::string& name,
                             const std::vector<double>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  write_attribute_raw(id_, partial_path(path_), object, name, H5T_IEEE_F64LE, space, values.data(),
                      H5T_NATIVE_DOUBLE);
}

void H5File::write_attribute(const std::string& object, const std::string& name, long long value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute_raw(id_, partial_path(path_), object, name, H5T_STD_I64LE, space, &value,
                      H5T_NATIVE_LLONG);
}

void H5File::write_attribute(const std::string& object, const std::string& name, bool value) {
  Handle type(make_bool_type(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const signed char v = value ? 1 : 0;
  write_attribute_raw(id_, partial_path(path_), object, name, type, space, &v, type);
}

void H5File::write_attribute(const std::string& object, const std::string& name,
                             const std::vector<bool>& values) {
  Handle type(make_bool_type(), H5Tclose);
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  std::vector<signed char> v(values.begin(), values.end());
  write_attribute_raw(id_, partial_path(path_), object, name, type, space, v.data(), type);
}

void H5File::write_attribute(const std::string& object, const std::string& name,
                             const std::string& value) {
  Handle type(make_string_type(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const char* text = value.c_str();
  write_attribute_raw(id_, partial_path(path_), object, name, type, space, &text, type);
}

template <class T>
Array<T> H5File::read(const std::string& dataset) const {
  const std::string where = path_ + ": dataset " + dataset;
  require_input(exists(dataset), where + " is missing");
  Handle ds(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  require_input(ds.valid(), where + " cannot be opened (expected a dataset)");
  Handle space(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  require_input(rank >= 0, where + " has an unreadable shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  Array<T> result;
  result.shape.assign(dims.begin(), dims.end());
  const std::size_t count = std::accumulate(result.shape.begin(), result.shape.end(),
                                            std::size_t{1}, std::multiplies<>());
  result.values.resize(count);
  if (count > 0)
    require_input(
        H5Dread(ds, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, result.values.data()) >= 0,
        where + " cannot be read as numbers");
  if (has_attribute(dataset, "units")) result.units = read_string_attribute(dataset, "units");
  return result;
}

bool H5File::has_attribute(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  return H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

namespace {

// The attribute `name` of `object`, opened, with `where` naming it for messages. (The object's
// handle may close: an open attribute keeps what it needs.)
Handle open_attribute(hid_t file, const std::string& path, const std::string& object,
                      const std::string& name, std::string& where) {
  where = path + ": attribute " + name + " of " + object;
  Handle obj = open_object(file, object, path);
  require_input(H5Aexists(obj, name.c_str()) > 0, where + " is missing");
  return Handle(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
}

template <class T>
std::vector<T> read_numeric_attribute(hid_t file, const std::string& path,
                                      const std::string& object, const std::string& name,
                                      const char* what) {
  std::string where;
  Handle attr = open_attribute(file, path, object, name, where);
  Handle space(H5Aget_space(attr), H5Sclose);
  std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!values.empty())
    require_input(H5Aread(attr, memory_type<T>(), values.data()) >= 0,
                  where + " cannot be read as " + what);
  return values;
}

}  // namespace

std::vector<double> H5File::read_double_attribute(const std::string& object,
                                                  const std::string& name) const {
  require_input(exists(object), path_ + ": " + object + " is missing");
  return read_numeric_attribute<double>(id_, path_, object, name, "numbers");
}

std::vector<long long> H5File::read_integer_attribute(const std::string& object,
                                                      const std::string& name) const {
  require_input(exists(object), path_ + ": " + object + " is missing");
  return read_numeric_attribute<long long>(id_, path_, object, name, "integers");
}

std::vector<bool> H5File::read_bool_attribute(const std::string& object,
                                              const std::string& name) const {
  require_input(exists(object), path_ + ": " + object + " is missing");
  std::string where;
  Handle attr = open_attribute(id_, path_, object, name, where);
  Handle space(H5Aget_space(attr), H5Sclose);
  Handle type(H5Aget_type(attr), H5Tclose);
  std::vector<signed char> raw(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  herr_t status = 0;
  if (!raw.empty()) {
    // HDF5 converts enum to enum by names, integers to integers: accept both encodings.
    if (H5Tget_class(type) == H5T_ENUM) {
      Handle bool_type(make_bool_type(), H5Tclose);
      status = H5Aread(attr, bool_type, raw.data());
    } else {
      status = H5Aread(attr, H5T_NATIVE_SCHAR, raw.data());
    }
  }
  require_input(status >= 0, where + " cannot be read as booleans");
  return std::vector<bool>(raw.begin(), raw.end());
}

std::string H5File::read_string_attribute(const std::string& object,
                                          const std::string& name) const {
  require_input(exists(object), path_ + ": " + object + " is missing");
  std::string where;
  Handle attr = open_attribute(id_, path_, object, name, where);
  Handle type(H5Aget_type(attr), H5Tclose);
  require_input(H5Tget_class(type) == H5T_STRING, where + " is not a string");
  if (H5Tis_variable_str(type) > 0) {
    Handle mem(make_string_type(), H5Tclose);
    char* text = nullptr;
    require_input(H5Aread(attr, mem, &text) >= 0, where + " cannot be read");
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(type);
  std::string value(size, '\0');
  require_input(H5Aread(attr, type, value.data()) >= 0, where + " cannot be read");
  value.resize(std::min(value.find('\0'), value.size()));
  return value;
}

template struct Array<double>;
template struct Array<int>;
template struct Array<long long>;
#define FORCECHAIN_IO_INSTANTIATE(T)                                                     \
  template void H5File::write<T>(const std::string&, const std::vector<T>&, std::size_t, \
                                 std::size_t, const std::string&);                       \
  template void H5File::write<T>(const std::string&, const std::vector<T>&,              \
                                 const std::vector<std::size_t>&, const std::string&);   \
  template Array<T> H5File::read<T>(const std::string&) const;
FORCECHAIN_IO_INSTANTIATE(double)
FORCECHAIN_IO_INSTANTIATE(int)
FORCECHAIN_IO_INSTANTIATE(long long)
#undef FORCECHAIN_IO_INSTANTIATE

}  // namespace forcechain::io
