#pragma once
// A thin RAII wrapper over the HDF5 C API (design.md: results.h5 and checkpoints). The HDF5
// headers stay in hdf5_file.cpp; handles are kept here as plain 64-bit integers (hid_t).
//
// Layout conventions, chosen so that h5py reads the files naturally:
//   - a dataset is row-major; rows × cols is 1-D when cols == 1, any rank with a shape;
//   - every dataset carries a variable-length UTF-8 string attribute `units` (SI);
//   - bools are stored as h5py's enum {FALSE = 0, TRUE = 1} over int8 (numpy reads bool).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace forcechain::io {

/// A dataset read back: its shape, its values (row-major) and its `units` attribute.
template <class T>
struct Array {
  std::vector<std::size_t> shape;  // empty for a scalar dataset
  std::vector<T> values;
  std::string units;  // "" when the dataset has none

  std::size_t rows() const { return shape.empty() ? 1 : shape[0]; }
  /// Product of all dimensions but the first (1 for a 1-D dataset).
  std::size_t cols() const;
};

class H5File {
 public:
  /// Creates (truncates) partial_path(path) for writing; commit() renames it to path. A file
  /// destroyed without commit() is closed and its partial file removed: nothing that looks
  /// finished is left behind. Throws InputError if the file cannot be created (e.g. the
  /// directory does not exist).
  static H5File create(const std::string& path);
  /// Opens path read-only. Throws InputError naming the file if it is missing or not HDF5.
  static H5File open_read(const std::string& path);

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  /// Closes the file and renames partial_path(path) to path. Only for files from create().
  void commit();

  /// The final path (not the partial one).
  const std::string& path() const { return path_; }

  /// True if the group or dataset at `object` (e.g. "/lattice/bond_nodes") exists.
  bool exists(const std::string& object) const;
  /// Names of the members of a group (sorted), e.g. the methods under "/contacts".
  std::vector<std::string> members(const std::string& group) const;

  /// Creates the group and any missing parents (no-op if it exists).
  void create_group(const std::string& group);

  /// Writes a rows × cols dataset (1-D when cols == 1) at `dataset`, creating groups as needed,
  /// with the attribute `units`. T is double, int or long long. values.size() == rows·cols.
  template <class T>
  void write(const std::string& dataset, const std::vector<T>& values, std::size_t rows,
             std::size_t cols, const std::string& units);
  /// Same with an explicit shape of any rank (e.g. M × dim × dim for tensors).
  template <class T>
  void write(const std::string& dataset, const std::vector<T>& values,
             const std::vector<std::size_t>& shape, const std::string& units);

  /// Attributes on a group or dataset (replaced if present).
  void write_attribute(const std::string& object, const std::string& name, double value);
  void write_attribute(const std::string& object, const std::string& name,
                       const std::vector<double>& values);
  void write_attribute(const std::string& object, const std::string& name, long long value);
  void write_attribute(const std::string& object, const std::string& name, bool value);
  void write_attribute(const std::string& object, const std::string& name,
                       const std::vector<bool>& values);
  void write_attribute(const std::string& object, const std::string& name,
                       const std::string& value);
  /// Without this overload a string literal would pick the bool one.
  void write_attribute(const std::string& object, const std::string& name, const char* value) {
    write_attribute(object, name, std::string(value));
  }

  /// Reads a dataset, converting its values to T (double, int or long long). Throws
  /// InputError naming the file and the dataset if it is missing or unreadable.
  template <class T>
  Array<T> read(const std::string& dataset) const;

  bool has_attribute(const std::string& object, const std::string& name) const;
  /// Attribute readers: throw InputError naming the file, object and attribute.
  std::vector<double> read_double_attribute(const std::string& object,
                                            const std::string& name) const;
  std::vector<long long> read_integer_attribute(const std::string& object,
                                                const std::string& name) const;
  std::vector<bool> read_bool_attribute(const std::string& object, const std::string& name) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;

 private:
  H5File(std::int64_t id, std::string path, bool writable);
  void close() noexcept;

  std::int64_t id_ = -1;  // hid_t
  std::string path_;
  bool writable_ = false;
};

}  // namespace forcechain::io
