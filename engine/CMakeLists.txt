# One static library per responsibility, so a change in one area rebuilds (and can break) only
# that area and the ones that depend on it. Data flows scene → model → kernel → analysis → io.
function(brisance_area name)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(brisance_${name} STATIC ${srcs})
  target_include_directories(brisance_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(brisance_${name} PUBLIC ${A_DEPS})
endfunction()

brisance_area(common DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
# The build a run log records: version, commit, compiler, build type and the flags every file
# gets. Only version.cpp sees them, so a new commit recompiles one file (and ccache can share
# every other object between checkouts).
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
get_directory_property(brisance_compile_options DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
string(JOIN " " brisance_cxx_flags ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}
       ${brisance_compile_options} ${OpenMP_CXX_FLAGS})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/common/version.cpp PROPERTIES
  COMPILE_DEFINITIONS "BRISANCE_VERSION=\"${PROJECT_VERSION}\";BRISANCE_GIT_COMMIT=\"${BRISANCE_GIT_COMMIT}\";BRISANCE_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";BRISANCE_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";BRISANCE_CXX_FLAGS=\"${brisance_cxx_flags}\"")
brisance_area(analysis DEPS brisance_common Eigen3::Eigen Boost::headers)
brisance_area(model DEPS brisance_common)
brisance_area(scene DEPS brisance_model TBB::tbb)
brisance_area(kernel DEPS brisance_model OpenMP::OpenMP_CXX)
brisance_area(loads DEPS brisance_kernel)
target_include_directories(brisance_common PUBLIC ${VALIJSON_INCLUDE_DIR})
brisance_area(io DEPS brisance_common brisance_analysis brisance_model brisance_kernel ZLIB::ZLIB)
# io: embedded schemas — compiled into brisance_io so the binary validates from any directory.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/schemas/job.schema.json ${PROJECT_SOURCE_DIR}/schemas/result.schema.json)
file(READ ${PROJECT_SOURCE_DIR}/schemas/job.schema.json BRISANCE_JOB_SCHEMA)
file(READ ${PROJECT_SOURCE_DIR}/schemas/result.schema.json BRISANCE_RESULT_SCHEMA)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/io/embedded_schemas.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/io/embedded_schemas.cpp @ONLY)
target_sources(brisance_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/io/embedded_schemas.cpp)
# end io: embedded schemas
brisance_area(api DEPS brisance_io brisance_scene brisance_kernel brisance_loads brisance_analysis)

brisance_area(verify DEPS brisance_api)
if(BRISANCE_MPI)
  brisance_area(parallel DEPS brisance_api MPI::MPI_CXX)
  # The C API only (the C++ bindings are deprecated).
  target_compile_definitions(brisance_parallel PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

add_library(brisance_engine INTERFACE)
target_link_libraries(brisance_engine INTERFACE brisance_api brisance_verify)

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(brisance ${app_srcs})
target_link_libraries(brisance PRIVATE brisance_engine brisance_server spdlog::spdlog)
if(BRISANCE_MPI)
  target_link_libraries(brisance PRIVATE brisance_parallel)
  target_compile_definitions(brisance PRIVATE BRISANCE_MPI=1)
else()
  target_compile_definitions(brisance PRIVATE BRISANCE_MPI=0)
endif()
