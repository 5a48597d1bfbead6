# Sensor models against the real simulated world (issue 4): scenario files, World, Bridge.
# The tests need only the scenario loader of tools/ (not the whole afrlio_tools with rendering,
# evaluation and odometry), so it is compiled here into a small library of its own.
find_package(yaml-cpp REQUIRED)
file(GLOB _scenario_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/scenario/*.cpp)
add_library(afrlio_test_scenario STATIC ${_scenario_sources})
target_link_libraries(afrlio_test_scenario PUBLIC afrlio_sim afrlio_sensors PRIVATE yaml-cpp)
target_compile_definitions(afrlio_test_scenario PUBLIC
  AFRLIO_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  AFRLIO_INSTALL_ASSETS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/afrlio/assets")
afrlio_target_options(afrlio_test_scenario)

afrlio_add_test(NAME sensors_world_radar SOURCES test_radar_world.cpp LIBS afrlio_test_scenario LABELS scenario)
afrlio_add_test(NAME sensors_world_gnss SOURCES test_gnss_world.cpp LIBS afrlio_test_scenario LABELS scenario)
afrlio_add_test(NAME sensors_world_lidar SOURCES test_lidar_world.cpp LIBS afrlio_test_scenario LABELS scenario)
afrlio_add_benchmark(NAME bench_sensors_world SOURCES bench_sensors_world.cpp LIBS afrlio_test_scenario)
