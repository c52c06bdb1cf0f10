#include "io/packing_import.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/errors.h"
#include "test_util.h"

namespace forcechain::io {
namespace {

using PackingImportTest = testing::ScratchDir;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST_F(PackingImportTest, CsvWithCommentsCommasBlankLinesAndHeader) {
  write_text("disks.csv",
             "# two disks\n"
             "x, y, r\n"
             "\n"
             "1.0, 2.0, 0.5   # first\n"
             "  3.0\t4.0  0.25\n"
             "5;6;1e-1\n");
  const auto p = read_packing_csv<2>(file("disks.csv"));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.center[0], Vec<2>(1, 2));
  EXPECT_EQ(p.center[1], Vec<2>(3, 4));
  EXPECT_EQ(p.center[2], Vec<2>(5, 6));
  EXPECT_EQ(p.radius, (std::vector<double>{0.5, 0.25, 0.1}));
  // Bounding box of the disks: min(c − r), max(c + r).
  EXPECT_DOUBLE_EQ(p.box.min[0], 0.5);
  EXPECT_DOUBLE_EQ(p.box.min[1], 1.5);
  EXPECT_DOUBLE_EQ(p.box.max[0], 5.1);
  EXPECT_DOUBLE_EQ(p.box.max[1], 6.1);
  EXPECT_EQ(p.box.periodic, (std::array<bool, 2>{false, false}));
}

TEST_F(PackingImportTest, CsvHeaderLocatesColumnsByName) {
  write_text("spheres.csv",
             "id,radius,z,y,x,extra\n"
             "7,0.5,3,2,1,99\n"
             "3,0.25,6,5,4,99\n");
  const auto p = read_packing_csv<3>(file("spheres.csv"));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.center[0], Vec<3>(1, 2, 3));
  EXPECT_EQ(p.center[1], Vec<3>(4, 5, 6));
  EXPECT_EQ(p.radius, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(p.id, (std::vector<int>{7, 3}));
}

TEST_F(PackingImportTest, CsvBoxFromTheSceneIsKept) {
  write_text("disks.txt", "0.5 0.5 0.1\n");
  Box<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(2, 1);
  box.periodic = {true, false};
  const auto p = read_packing_csv<2>(file("disks.txt"), box);
  EXPECT_EQ(p.box.max, Vec<2>(2, 1));
  EXPECT_TRUE(p.box.periodic[0]);
}

TEST_F(PackingImportTest, CsvBadLineNamesFileLineAndContent) {
  write_text("bad.csv",
             "# header comment\n"
             "1 2 0.5\n"
             "\n"
             "3 4\n");
  const std::string m = message_of([&] { read_packing_csv<2>(file("bad.csv")); });
  EXPECT_NE(m.find("bad.csv:4:"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 3 numbers 'x y r'"), std::string::npos) << m;
  EXPECT_NE(m.find("found '3 4'"), std::string::npos) << m;

  write_text("bad3.csv", "1 2 3 0.5\n1 2 3 abc\n");
  const std::string m3 = message_of([&] { read_packing_csv<3>(file("bad3.csv")); });
  EXPECT_NE(m3.find("bad3.csv:2: expected 4 numbers 'x y z r', found '1 2 3 abc'"),
            std::string::npos)
      << m3;
}

TEST_F(PackingImportTest, CsvInvalidPackingAndMissingFile) {
  write_text("negative.csv", "1 1 -0.5\n");
  EXPECT_THROW(read_packing_csv<2>(file("negative.csv")), InputError);  // validate_packing
  write_text("empty.csv", "# nothing\n\n");
  EXPECT_NE(message_of([&] { read_packing_csv<2>(file("empty.csv")); }).find("no particles"),
            std::string::npos);
  EXPECT_NE(message_of([&] { read_packing_csv<2>(file("absent.csv")); }).find("absent.csv"),
            std::string::npos);
}

// Two frames; the last one counts. Atoms out of order, columns in LAMMPS' usual custom order.
const char* dump =
    "ITEM: TIMESTEP\n"
    "0\n"
    "ITEM: NUMBER OF ATOMS\n"
    "1\n"
    "ITEM: BOX BOUNDS ff ff ff\n"
    "0 1\n0 1\n0 1\n"
    "ITEM: ATOMS id type x y z radius\n"
    "1 1 0.5 0.5 0.5 0.1\n"
    "ITEM: TIMESTEP\n"
    "1000\n"
    "ITEM: NUMBER OF ATOMS\n"
    "3\n"
    "ITEM: BOX BOUNDS pp pp fm\n"
    "-1.0 1.0\n"
    "0.0 2.0\n"
    "0.0 4.0e+00\n"
    "ITEM: ATOMS id type x y z radius vx\n"
    "3 2 0.5 1.5 3.0 0.2 0\n"
    "1 1 -0.5 0.5 1.0 0.1 0\n"
    "2 1 1.5 1.0 2.0 0.15 0\n";

TEST_F(PackingImportTest, LammpsDumpLastFrame) {
  write_text("run.dump", dump);
  const auto p = read_lammps_dump(file("run.dump"));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.id, (std::vector<int>{1, 2, 3}));  // sorted by id
  EXPECT_EQ(p.label, (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(p.center[0], Vec<3>(-0.5, 0.5, 1.0));
  // x = 1.5 is outside [-1, 1] on a periodic axis: wrapped to −0.5.
  EXPECT_DOUBLE_EQ(p.center[1][0], -0.5);
  EXPECT_EQ(p.radius, (std::vector<double>{0.1, 0.15, 0.2}));
  EXPECT_EQ(p.box.min, Vec<3>(-1, 0, 0));
  EXPECT_EQ(p.box.max, Vec<3>(1, 2, 4));
  EXPECT_EQ(p.box.periodic, (std::array<bool, 3>{true, true, false}));
}

TEST_F(PackingImportTest, LammpsDumpScaledCoordinatesAndDiameter) {
  write_text("scaled.dump",
             "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
             "ITEM: BOX BOUNDS ff ff ff\n0 2\n0 4\n0 8\n"
             "ITEM: ATOMS id xs ys zs diameter\n"
             "5 0.5 0.25 0.125 0.2\n");
  const auto p = read_lammps_dump(file("scaled.dump"));
  EXPECT_EQ(p.center[0], Vec<3>(1, 1, 1));
  EXPECT_DOUBLE_EQ(p.radius[0], 0.1);
}

TEST_F(PackingImportTest, LammpsDumpErrors) {
  write_text("no_radius.dump",
             "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
             "ITEM: ATOMS id type x y z\n1 1 0.5 0.5 0.5\n");
  EXPECT_NE(message_of([&] { read_lammps_dump(file("no_radius.dump")); }).find("radius"),
            std::string::npos);
  write_text("short.dump",
             "ITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
             "ITEM: ATOMS id type x y z radius\n1 1 0.5 0.5 0.5 0.1\n");
  EXPECT_NE(message_of([&] { read_lammps_dump(file("short.dump")); }).find("ends before"),
            std::string::npos);
  write_text("bad_atom.dump",
             "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
             "ITEM: ATOMS id type x y z radius\n1 1 0.5 nan? 0.5 0.1\n");
  EXPECT_NE(message_of([&] { read_lammps_dump(file("bad_atom.dump")); }).find("bad_atom.dump:8:"),
            std::string::npos);
  write_text("triclinic.dump",
             "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 1 0\n0 1 0\n0 1 0\n");
  EXPECT_NE(message_of([&] { read_lammps_dump(file("triclinic.dump")); }).find("triclinic"),
            std::string::npos);
  write_text("outside.dump",
             "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
             "ITEM: ATOMS id type x y z radius\n1 1 5 0.5 0.5 0.1\n");
  EXPECT_THROW(read_lammps_dump(file("outside.dump")), InputError);  // validate_packing
}

}  // namespace
}  // namespace forcechain::io
