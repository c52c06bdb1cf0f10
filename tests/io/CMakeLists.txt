# The VTK tests read the files back with VTK's own XML readers (an independent parser).
# FiltersCore: vtkCutter, ParaView's Slice, on the 3D cells.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML FiltersCore)

forcechain_test(test_io_hdf5 SOURCES test_hdf5_file.cpp test_results_file.cpp
                LIBS forcechain_io LABEL unit)
forcechain_test(test_io_import SOURCES test_packing_import.cpp LIBS forcechain_io LABEL unit)
forcechain_test(test_io_vtk SOURCES test_vtk_output.cpp LIBS forcechain_io ${VTK_LIBRARIES}
                LABEL unit)
# MD checkpoints (bit-for-bit restart, 2D and 3D) and the MD output series.
forcechain_test(test_io_md_checkpoint SOURCES test_md_checkpoint.cpp
                LIBS forcechain_io forcechain_dem LABEL verification)
# data/md_checkpoint_v1_2d.h5: md_checkpoint_fixture.h's state as the version 1 writer wrote it.
target_compile_definitions(test_io_md_checkpoint PRIVATE
                           FORCECHAIN_IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
forcechain_test(test_io_md_series SOURCES test_md_series.cpp
                LIBS forcechain_io forcechain_dem ${VTK_LIBRARIES} LABEL unit)
foreach(t test_io_hdf5 test_io_import test_io_vtk test_io_md_checkpoint test_io_md_series)
  target_sources(${t} PRIVATE test_util.h vtk_test_util.h)
endforeach()

# Both HDF5 flavours in one MPI executable, as in the app (deal.II links libhdf5_openmpi):
# forcechain_io must still call the serial one and both must work.
find_library(FORCECHAIN_HDF5_OPENMPI_LIBRARY hdf5 PATHS /usr/lib/x86_64-linux-gnu/hdf5/openmpi NO_DEFAULT_PATH)
find_path(FORCECHAIN_HDF5_OPENMPI_INCLUDE hdf5.h PATHS /usr/include/hdf5/openmpi NO_DEFAULT_PATH)
if(FORCECHAIN_HDF5_OPENMPI_LIBRARY AND FORCECHAIN_HDF5_OPENMPI_INCLUDE)
  forcechain_test(test_io_hdf5_flavours SOURCES test_hdf5_flavours.cpp parallel_hdf5_part.cpp
                  LIBS forcechain_io MPI::MPI_CXX ${FORCECHAIN_HDF5_OPENMPI_LIBRARY} LABEL unit)
  set_source_files_properties(parallel_hdf5_part.cpp TARGET_DIRECTORY test_io_hdf5_flavours
                              PROPERTIES INCLUDE_DIRECTORIES ${FORCECHAIN_HDF5_OPENMPI_INCLUDE})
endif()
