file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(brisance_server STATIC ${srcs})
target_include_directories(brisance_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brisance_server PUBLIC brisance_engine PkgConfig::HTTPLIB SQLite::SQLite3
                      TBB::tbb Threads::Threads)
