# forcechain_io: HDF5 results, VTK XML output, CSV and LAMMPS-dump import (design.md).
# VTK and HDF5 stay PRIVATE: no public header of this module includes them.

# HDF5: the serial C library. Debian ships a serial and an OpenMPI flavour side by side; the
# OpenMPI one is the pkg-config / h5pcc default (alternatives priority), and FindHDF5 would take
# it when HDF5_PREFER_PARALLEL is set. results.h5 is written by one rank, so the serial one is
# the right one. Both flavours export the same names, versioned (HDF5_SERIAL_1.8.7 vs
# HDF5_MPI_1.8.7), and a reference is bound to the first library that defines it at link time:
# a static forcechain_io linked into the app after deal.II (which brings libhdf5_openmpi) would
# silently call the MPI flavour. So forcechain_io is a shared library, linked (--no-undefined)
# against the serial one: its references carry HDF5_SERIAL_1.8.7 whatever the executable links.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "forcechain_io needs the serial HDF5 C library, FindHDF5 found a parallel "
                      "one (${HDF5_C_LIBRARIES}). Set HDF5_C_COMPILER_EXECUTABLE=/usr/bin/h5cc.")
endif()
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

add_library(forcechain_io SHARED hdf5_file.cpp results_file.cpp packing_import.cpp vtk_output.cpp
                                md_checkpoint.cpp md_series.cpp)
# The static forcechain_core objects pulled into this library stay private to it (the
# executable has its own copy).
target_link_options(forcechain_io PRIVATE LINKER:--no-undefined LINKER:--exclude-libs,ALL)
# Only core: the lattice's and MD's plain types that io writes live there (core/lattice_*.h,
# core/md_state.h), not in mesh/, lattice/ or dem/.
target_link_libraries(forcechain_io PUBLIC forcechain_core PRIVATE ${VTK_LIBRARIES})
target_include_directories(forcechain_io PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(forcechain_io PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(forcechain_io PRIVATE ${HDF5_C_LIBRARIES})
