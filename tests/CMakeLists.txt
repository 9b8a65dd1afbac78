find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder under tests/. Test names containing "Slow" carry the ctest
# label `slow` and are left out of the default run (`ctest -LE slow`).
function(brisance_test_dir dir)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${dir} ${srcs})
  target_link_libraries(test_${dir} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(test_${dir} PRIVATE
    BRISANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BRISANCE_BINARY="$<TARGET_FILE:brisance>")
  gtest_discover_tests(test_${dir} TEST_FILTER "-*Slow*" DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 600)
  gtest_discover_tests(test_${dir} TEST_FILTER "*Slow*" DISCOVERY_TIMEOUT 60
                       TEST_SUFFIX ".slow" PROPERTIES LABELS slow ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 3600)
endfunction()

brisance_test_dir(analysis DEPS brisance_analysis)
brisance_test_dir(model DEPS brisance_engine)
brisance_test_dir(kernel DEPS brisance_engine)
brisance_test_dir(scene DEPS brisance_engine)
brisance_test_dir(io DEPS brisance_engine)
brisance_test_dir(verify DEPS brisance_engine)
brisance_test_dir(loads DEPS brisance_engine)
brisance_test_dir(cli DEPS brisance_engine)
brisance_test_dir(api DEPS brisance_engine)
brisance_test_dir(server DEPS brisance_server)
# The CLI tests drive the real binary.
foreach(t test_cli test_server)
  if(TARGET ${t})
    add_dependencies(${t} brisance)
  endif()
endforeach()
