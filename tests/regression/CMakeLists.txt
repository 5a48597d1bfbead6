# Scenario regressions (issue 8, item 5): the paper's orderings end to end with `afrlio run` on
# the bundled scenarios, fixed seeds; a regression of any figure fails the suite.
find_package(nlohmann_json 3 REQUIRED)
afrlio_add_test(NAME regression_smoke_table
  SOURCES test_paper_smoke.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS scenario TIMEOUT 600)
target_include_directories(regression_smoke_table PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(regression_smoke_table afrlio)
afrlio_add_test(NAME regression_tunnel_gps
  SOURCES test_tunnel_gps.cpp
  LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
  LABELS scenario slow TIMEOUT 900)
target_include_directories(regression_tunnel_gps PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(regression_tunnel_gps afrlio)
afrlio_add_test(NAME regression_tunnel_gps_long
  SOURCES test_tunnel_gps_long.cpp
  LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
  LABELS scenario slow TIMEOUT 900)
target_include_directories(regression_tunnel_gps_long PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(regression_tunnel_gps_long afrlio)
