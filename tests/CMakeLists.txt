find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder under tests/. Test names containing "Slow" carry the ctest
# label `slow` and are left out of the default run (`ctest -LE slow`). Names containing
# "Hostile" (the service under misbehaving clients) carry the label `hostile` and stay in the
# default run (`ctest -L hostile` runs them alone).
function(brisance_test_dir dir)
  cmake_parse_arguments(A "" "" "DEPS;LABELS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${dir} ${srcs})
  target_link_libraries(test_${dir} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(test_${dir} PRIVATE
    BRISANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BRISANCE_BINARY="$<TARGET_FILE:brisance>")
  set(labels)
  if(A_LABELS)
    set(labels LABELS ${A_LABELS})
  endif()
  gtest_discover_tests(test_${dir} TEST_FILTER "-*Slow*:*Hostile*" DISCOVERY_TIMEOUT 60
                       PROPERTIES ${labels} ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 600)
  gtest_discover_tests(test_${dir} TEST_FILTER "*Hostile*-*Slow*" DISCOVERY_TIMEOUT 60
                       TEST_SUFFIX ".hostile" PROPERTIES LABELS hostile
                       ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 600)
  gtest_discover_tests(test_${dir} TEST_FILTER "*Slow*" DISCOVERY_TIMEOUT 60
                       TEST_SUFFIX ".slow" PROPERTIES LABELS slow ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 3600)
endfunction()

brisance_test_dir(common DEPS brisance_common)
brisance_test_dir(analysis DEPS brisance_analysis)
brisance_test_dir(model DEPS brisance_engine)
brisance_test_dir(kernel DEPS brisance_engine)
brisance_test_dir(scene DEPS brisance_engine)
brisance_test_dir(io DEPS brisance_engine)
brisance_test_dir(verify DEPS brisance_engine)
brisance_test_dir(loads DEPS brisance_engine)
brisance_test_dir(cli DEPS brisance_engine)
brisance_test_dir(api DEPS brisance_engine)
brisance_test_dir(server DEPS brisance_server PkgConfig::HTTPLIB)
brisance_test_dir(executors DEPS brisance_server PkgConfig::HTTPLIB)
# A one-node Slurm cluster started by the tests themselves (root, slurm-wlm, munge: see
# deploy/install-deps.sh --with-slurm); label `slurm`. Without them they skip with the reason.
brisance_test_dir(slurm DEPS brisance_server PkgConfig::HTTPLIB LABELS slurm)
# `cmake --install` of this build into a temporary prefix, and a run of what it installed.
brisance_test_dir(install DEPS brisance_server)
target_compile_definitions(test_install PRIVATE BRISANCE_BUILD_DIR="${PROJECT_BINARY_DIR}")
# The CLI tests drive the real binary.
foreach(t test_cli test_server test_executors test_slurm test_install)
  if(TARGET ${t})
    add_dependencies(${t} brisance)
  endif()
endforeach()

# Runs split over MPI ranks (ctest label `mpi`; part of the default run, where mpirun starts 2
# and 3 ranks, oversubscribing the cores as needed).
if(BRISANCE_MPI)
  set(mpirun_flags --allow-run-as-root --oversubscribe --bind-to none)
  # Kernel level: every rank runs every test (tests/mpi/main.cpp).
  file(GLOB mpi_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  add_executable(test_mpi ${mpi_srcs})
  target_link_libraries(test_mpi PRIVATE brisance_engine brisance_parallel GTest::gtest)
  target_compile_definitions(test_mpi PRIVATE BRISANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Every test on 2 ranks; on 3 (an uneven split of the blocks) the irregular scenes.
  add_test(NAME mpi.split_run.np2
           COMMAND ${BRISANCE_MPIEXEC} ${mpirun_flags} -np 2 $<TARGET_FILE:test_mpi>)
  add_test(NAME mpi.split_run.np3
           COMMAND ${BRISANCE_MPIEXEC} ${mpirun_flags} -np 3 $<TARGET_FILE:test_mpi>
                   --gtest_filter=*Crack*:*Cylinder*:*Halo*:*Exact*:*LoadStates*)
  set_tests_properties(mpi.split_run.np2 mpi.split_run.np3 PROPERTIES LABELS mpi TIMEOUT 1200
                       ENVIRONMENT "OMP_WAIT_POLICY=passive;OMP_NUM_THREADS=1")
  # The command line under mpirun, and a failure on one rank.
  add_executable(mpi_failure_drill ${CMAKE_CURRENT_SOURCE_DIR}/ranks/drill/failure_drill.cpp)
  target_link_libraries(mpi_failure_drill PRIVATE brisance_parallel)
  add_executable(test_ranks ${CMAKE_CURRENT_SOURCE_DIR}/ranks/test_ranks_cli.cpp)
  target_link_libraries(test_ranks PRIVATE brisance_engine GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_ranks PRIVATE
    BRISANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BRISANCE_BINARY="$<TARGET_FILE:brisance>"
    BRISANCE_MPIEXEC="${BRISANCE_MPIEXEC}" BRISANCE_FAILURE_DRILL="$<TARGET_FILE:mpi_failure_drill>")
  add_dependencies(test_ranks brisance mpi_failure_drill)
  gtest_discover_tests(test_ranks DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS mpi ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 1200)
endif()
