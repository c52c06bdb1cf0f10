// Compiled against the OpenMPI flavour of HDF5 (include dir set in CMakeLists.txt).
#include <hdf5.h>
#include <mpi.h>

/// Creates a file through MPI-IO with a dataset of one value; returns the value read back
/// through the parallel library, or −1 on failure.
double parallel_hdf5_round_trip(const char* path) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, MPI_COMM_WORLD, MPI_INFO_NULL);
  hid_t file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (file < 0) return -1;
  const hsize_t n = 1;
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t ds = H5Dcreate2(file, "x", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double value = 42.5;
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  double back = -1;
  H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &back);
  H5Dclose(ds);
  H5Sclose(space);
  return H5Fclose(file) < 0 ? -1 : back;
}

/// True if this object's HDF5 is the parallel build (H5Pset_fapl_mpio exists only there).
bool parallel_hdf5_is_parallel() {
#ifdef H5_HAVE_PARALLEL
  return true;
#else
  return false;
#endif
}
