file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/http/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/executors/*.cpp)
add_library(brisance_server STATIC ${srcs})
target_include_directories(brisance_server PUBLIC ${PROJECT_SOURCE_DIR})
# The HTTP transport is Boost.Beast/Asio (header-only, from Debian's libboost-dev).
target_link_libraries(brisance_server PUBLIC brisance_engine Boost::headers SQLite::SQLite3
                      TBB::tbb Threads::Threads)
