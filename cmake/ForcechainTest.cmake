# forcechain_test(NAME name SOURCES ... LIBS ... LABEL unit|verification|mpi [NP n] [NO_GTEST_MAIN]
#                 [SUITES suite ...])
# (the name may also come first without NAME). One GoogleTest executable per call, registered
# with ctest under its label. NO_GTEST_MAIN: the test brings its own main (MPI, Trilinos).
# SUITES: one ctest per GoogleTest suite (name_suite, --gtest_filter=suite.*) instead of one for
# the whole executable, for executables whose suites together approach the timeout; they then
# run in parallel under ctest -j and each has the timeout to itself.
function(forcechain_test)
  cmake_parse_arguments(T "NO_GTEST_MAIN" "NAME;LABEL;NP" "SOURCES;LIBS;SUITES" ${ARGN})
  if(NOT T_NAME)
    list(POP_FRONT T_UNPARSED_ARGUMENTS T_NAME)
  endif()
  set(name ${T_NAME})
  add_executable(${name} ${T_SOURCES})
  if(T_NO_GTEST_MAIN)
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest)
  else()
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(T_LABEL STREQUAL "mpi")
    if(NOT T_NP)
      set(T_NP 2)
    endif()
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${T_NP} --oversubscribe
                     $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1"
      PROCESSORS ${T_NP} LABELS ${T_LABEL} TIMEOUT 300)
  elseif(T_SUITES)
    # Every suite of the sources must be listed, or it would not run at all.
    foreach(source ${T_SOURCES})
      file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${source} lines REGEX "^TEST(_F|_P)?\\(")
      foreach(line ${lines})
        string(REGEX REPLACE "^TEST(_F|_P)?\\(([A-Za-z0-9_]+).*" "\\2" suite "${line}")
        if(NOT suite IN_LIST T_SUITES)
          message(FATAL_ERROR "forcechain_test(${name}): suite ${suite} of ${source} is not in SUITES")
        endif()
      endforeach()
    endforeach()
    foreach(suite ${T_SUITES})
      # A TEST_P suite's tests are named Instantiation/suite.test/parameter.
      add_test(NAME ${name}_${suite} COMMAND ${name} --gtest_filter=${suite}.*:*/${suite}.*)
      set_tests_properties(${name}_${suite} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
                                                       LABELS ${T_LABEL} TIMEOUT 300)
    endforeach()
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" LABELS ${T_LABEL}
                                            TIMEOUT 300)
  endif()
endfunction()
