#include "io/hdf5_file.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "test_util.h"

namespace forcechain::io {
namespace {

using H5FileTest = testing::ScratchDir;

TEST_F(H5FileTest, DatasetsRoundTripWithShapeAndUnits) {
  const std::string path = file("round_trip.h5");
  const std::vector<double> matrix = {1.5, -2.25, 3, 4, 5e-300, 6e300};  // 3 × 2
  const std::vector<int> column = {-1, 0, 7, 2147483647};                // 4
  const std::vector<long long> big = {1LL << 40, -(1LL << 50)};          // 2 × 1 → 1-D
  std::vector<double> tensor(2 * 3 * 3);                                 // 2 × 3 × 3
  for (std::size_t k = 0; k < tensor.size(); ++k) tensor[k] = 0.5 * k;
  {
    H5File f = H5File::create(path);
    f.write("/a/b/matrix", matrix, 3, 2, "m");
    f.write("/a/column", column, 4, 1, "1");
    f.write("/big", big, 2, 1, "N");
    f.write("/c/tensor", tensor, {2, 3, 3}, "Pa");
    f.write("/c/empty", std::vector<double>{}, 0, 3, "m");
    f.commit();
  }
  EXPECT_TRUE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));

  const H5File f = H5File::open_read(path);
  EXPECT_TRUE(f.exists("/a/b/matrix"));
  EXPECT_TRUE(f.exists("/a/b"));
  EXPECT_FALSE(f.exists("/a/b/nothing"));
  EXPECT_FALSE(f.exists("/x/y/z"));  // missing intermediate group: false, not an error
  EXPECT_EQ(f.members("/a"), (std::vector<std::string>{"b", "column"}));

  const auto m = f.read<double>("/a/b/matrix");
  EXPECT_EQ(m.shape, (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(m.rows(), 3u);
  EXPECT_EQ(m.cols(), 2u);
  EXPECT_EQ(m.values, matrix);  // bit-exact: IEEE doubles are stored as such
  EXPECT_EQ(m.units, "m");

  const auto c = f.read<int>("/a/column");
  EXPECT_EQ(c.shape, (std::vector<std::size_t>{4}));
  EXPECT_EQ(c.values, column);
  EXPECT_EQ(c.units, "1");

  const auto b = f.read<long long>("/big");
  EXPECT_EQ(b.shape, (std::vector<std::size_t>{2}));
  EXPECT_EQ(b.values, big);
  EXPECT_EQ(b.units, "N");

  const auto t = f.read<double>("/c/tensor");
  EXPECT_EQ(t.shape, (std::vector<std::size_t>{2, 3, 3}));
  EXPECT_EQ(t.cols(), 9u);
  EXPECT_EQ(t.values, tensor);
  EXPECT_EQ(t.units, "Pa");

  const auto e = f.read<double>("/c/empty");
  EXPECT_EQ(e.shape, (std::vector<std::size_t>{0, 3}));
  EXPECT_TRUE(e.values.empty());

  // Integers read as doubles convert exactly (HDF5's own conversion).
  EXPECT_EQ(f.read<double>("/a/column").values[3], 2147483647.0);
}

TEST_F(H5FileTest, LargeDatasetsAreChunkedAndStillExact) {
  const std::string path = file("large.h5");
  std::vector<double> values(3 * 20000);
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = std::sin(0.001 * k);
  {
    H5File f = H5File::create(path);
    f.write("/large", values, 20000, 3, "m");
    f.commit();
  }
  const auto a = H5File::open_read(path).read<double>("/large");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{20000, 3}));
  EXPECT_EQ(a.values, values);
}

TEST_F(H5FileTest, AttributesRoundTrip) {
  const std::string path = file("attributes.h5");
  {
    H5File f = H5File::create(path);
    f.create_group("/g/h");
    f.write_attribute("/g/h", "scale", 2.5);
    f.write_attribute("/g/h", "box_min", std::vector<double>{-1, 0.5, 2});
    f.write_attribute("/g/h", "converged", true);
    f.write_attribute("/g/h", "periodic", std::vector<bool>{true, false, true});
    f.write_attribute("/g/h", "method", "lem");  // a literal: the string overload, not bool
    f.write_attribute("/g/h", "steps", 123456789012LL);
    f.write_attribute("/g/h", "scale", 3.5);  // replaced, not an error
    f.write_attribute("/", "dim", 2LL);
    f.commit();
  }
  const H5File f = H5File::open_read(path);
  EXPECT_EQ(f.read_double_attribute("/g/h", "scale"), std::vector<double>{3.5});
  EXPECT_EQ(f.read_double_attribute("/g/h", "box_min"), (std::vector<double>{-1, 0.5, 2}));
  EXPECT_EQ(f.read_bool_attribute("/g/h", "converged"), std::vector<bool>{true});
  EXPECT_EQ(f.read_bool_attribute("/g/h", "periodic"), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(f.read_string_attribute("/g/h", "method"), "lem");
  EXPECT_EQ(f.read_integer_attribute("/g/h", "steps"), std::vector<long long>{123456789012LL});
  EXPECT_EQ(f.read_integer_attribute("/", "dim"), std::vector<long long>{2});
  EXPECT_TRUE(f.has_attribute("/g/h", "method"));
  EXPECT_FALSE(f.has_attribute("/g/h", "nothing"));
  EXPECT_FALSE(f.has_attribute("/nothing", "method"));
}

TEST_F(H5FileTest, ReadErrorsNameTheFileAndTheDataset) {
  const std::string path = file("errors.h5");
  {
    H5File f = H5File::create(path);
    f.write("/present", std::vector<double>{1}, 1, 1, "m");
    f.commit();
  }
  const H5File f = H5File::open_read(path);
  try {
    f.read<double>("/lattice/node_position");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/lattice/node_position"), std::string::npos) << e.what();
  }
  EXPECT_THROW(f.read_string_attribute("/present", "nothing"), InputError);

  try {
    H5File::open_read(file("missing.h5"));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos) << e.what();
  }
  write_text("text.h5", "not hdf5\n");
  EXPECT_THROW(H5File::open_read(file("text.h5")), InputError);
}

TEST_F(H5FileTest, UncommittedFileLeavesNothingBehind) {
  const std::string path = file("abandoned.h5");
  {
    H5File f = H5File::create(path);
    f.write("/x", std::vector<double>{1, 2}, 2, 1, "m");
    EXPECT_TRUE(exists(partial_path(path)));  // being written under the partial name
    EXPECT_FALSE(exists(path));
  }  // destroyed without commit, as when a writer throws
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));
}

TEST_F(H5FileTest, CreateInAMissingDirectoryIsAnInputError) {
  const std::string path = file("no/such/dir/results.h5");
  EXPECT_THROW(H5File::create(path), InputError);
  EXPECT_FALSE(exists(path));
}

}  // namespace
}  // namespace forcechain::io
