find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE brisance_engine benchmark::benchmark)
endforeach()

# Driver of the speed-vs-accuracy charts (bench/speed_accuracy/run_all.sh); not a Google
# Benchmark case, so it is not in the glob above.
add_executable(sa_driver ${CMAKE_CURRENT_SOURCE_DIR}/speed_accuracy/sa_driver.cpp)
target_link_libraries(sa_driver PRIVATE brisance_engine benchmark::benchmark)
# brisance's side of bench/peers.sh (the peers' FCC punch problem).
add_executable(peer_punch ${CMAKE_CURRENT_SOURCE_DIR}/drivers/peer_punch.cpp)
target_link_libraries(peer_punch PRIVATE brisance_engine)
# The measured P-wave speed of a packed bar (the beam-width calibration, README).
add_executable(scene_wave_speed ${CMAKE_CURRENT_SOURCE_DIR}/drivers/scene_wave_speed.cpp)
target_link_libraries(scene_wave_speed PRIVATE brisance_engine)
