cmake_minimum_required(VERSION 3.22)
project(brisance VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BRISANCE_NATIVE "Tune for the build machine (-march=native)" OFF)
option(BRISANCE_BUILD_TESTS "Build tests" ON)
option(BRISANCE_BUILD_BENCH "Build benchmarks" ON)

# No -ffast-math: the kernel must stay bit-identical for any thread count and IEEE-exact in
# the antisymmetric pair forces; vectorization comes from the SoA layout, not from reassociation.
add_compile_options(-Wall -Wextra)
if(BRISANCE_NATIVE)
  # GCC contracts a*b+c into an FMA in C++ wherever the target has one (hundreds in the kernel's
  # files), which would give other bits than the portable build; off keeps them.
  add_compile_options(-march=native -ffp-contract=off)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library without a CMake config; pkg-config carries its
# compile definitions (OpenSSL/zlib/brotli support), which must match the library's build.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
# Domain decomposition over MPI ranks (engine/parallel): on by default when Open MPI is found;
# -DBRISANCE_MPI=OFF builds the one-process engine only.
find_package(MPI QUIET COMPONENTS CXX)
option(BRISANCE_MPI "Split a run over MPI ranks (mpirun -np R brisance run)" ${MPI_CXX_FOUND})
if(BRISANCE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_program(BRISANCE_MPIEXEC NAMES mpirun mpiexec REQUIRED)
endif()
message(STATUS "brisance: MPI domain decomposition ${BRISANCE_MPI}")

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE BRISANCE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BRISANCE_GIT_COMMIT)
  set(BRISANCE_GIT_COMMIT "unknown")
endif()

add_subdirectory(engine)
add_subdirectory(server)
include(cmake/install_and_package.cmake)

if(BRISANCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BRISANCE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
