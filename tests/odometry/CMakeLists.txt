# The odometry front end (issue 6, items 4-9): LIO / RIO / LRIO / AF-RLIO driven by the simulator.
add_library(afrlio_odometry_harness STATIC odometry_harness.cpp switching.cpp)
target_link_libraries(afrlio_odometry_harness PUBLIC afrlio_fusion afrlio_sim)
target_include_directories(afrlio_odometry_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
afrlio_target_options(afrlio_odometry_harness)

# Development probe: per-frame trace of one scene (not run by ctest).
add_executable(odometry_probe odometry_probe.cpp)
target_link_libraries(odometry_probe PRIVATE afrlio_odometry_harness afrlio_tools)
afrlio_target_options(odometry_probe)

afrlio_add_test(NAME test_odometry_units
  SOURCES test_odometry_units.cpp
  LIBS afrlio_fusion)

add_executable(odometry_probe_registration odometry_probe_registration.cpp)
target_link_libraries(odometry_probe_registration PRIVATE afrlio_odometry_harness afrlio_tools)
afrlio_target_options(odometry_probe_registration)

# Gates (fixed seeds, GPS off). Each simulates its scene once and runs the methods side by side.
afrlio_add_test(NAME test_odometry_clear SOURCES test_odometry_clear.cpp
  LIBS afrlio_odometry_harness LABELS scenario TIMEOUT 600)
afrlio_add_test(NAME test_odometry_smoke SOURCES test_odometry_smoke.cpp
  LIBS afrlio_odometry_harness LABELS scenario TIMEOUT 600)
afrlio_add_test(NAME test_odometry_tunnel SOURCES test_odometry_tunnel.cpp
  LIBS afrlio_odometry_harness LABELS scenario TIMEOUT 600)
afrlio_add_test(NAME test_odometry_robustness SOURCES test_odometry_robustness.cpp
  LIBS afrlio_odometry_harness LABELS scenario TIMEOUT 600)
afrlio_add_test(NAME test_odometry_memory SOURCES test_odometry_memory.cpp
  LIBS afrlio_odometry_harness LABELS scenario slow TIMEOUT 600)

# Speed per VLP-16 frame (median / p99 counters), one core.
afrlio_add_benchmark(NAME bench_odometry SOURCES bench_odometry.cpp LIBS afrlio_odometry_harness)

# Issue 6: far walls alone along the road are no degeneracy (fusion/degeneracy_evidence.hpp).
afrlio_add_test(NAME test_odometry_far_walls SOURCES test_odometry_far_walls.cpp
  LIBS afrlio_odometry_harness LABELS scenario TIMEOUT 600)

# The LiDAR update restricted to its well-conditioned subspace (radar mode in a tunnel).
afrlio_add_test(NAME test_odometry_well_conditioned SOURCES test_well_conditioned_model.cpp
  LIBS afrlio_fusion afrlio_sensors)
