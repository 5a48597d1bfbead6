# The precipitation (snow) filter of the LiDAR pre-processing (issue 8, R_A2 snowy scene).
afrlio_add_test(NAME fusion_precip_filter SOURCES test_precipitation_filter.cpp LIBS afrlio_fusion)

# Scoring against the simulator's labels (tests and probe only; the filter never sees them).
add_library(afrlio_precip_score STATIC snow_score.cpp)
target_link_libraries(afrlio_precip_score PUBLIC afrlio_fusion afrlio_sim)
target_include_directories(afrlio_precip_score PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
afrlio_target_options(afrlio_precip_score)

# On simulated snowy scans of scenarios/snowy_campus.yaml at 0.1 and 0.5 mm/h.
afrlio_add_test(NAME fusion_precip_snow_scans SOURCES test_snow_scans.cpp
  LIBS afrlio_precip_score afrlio_tools LABELS scenario TIMEOUT 300)

# The odometry in snow with the filter on and off (a short loop of snowy_campus, GPS off).
afrlio_add_test(NAME fusion_precip_odometry_snow SOURCES test_odometry_snow.cpp
  LIBS afrlio_odometry_harness afrlio_tools LABELS scenario TIMEOUT 600)

# Development probe (not run by ctest): precision / recall / timing and APE on a scenario.
add_executable(precip_probe precip_probe.cpp)
target_link_libraries(precip_probe PRIVATE afrlio_precip_score afrlio_odometry_harness afrlio_tools)
afrlio_target_options(precip_probe)

afrlio_add_benchmark(NAME bench_precipitation_filter SOURCES bench_precipitation_filter.cpp LIBS afrlio_fusion)
