# Scenario regressions (issue 8, item 5): the paper's orderings end to end with `afrlio run` on
# the bundled scenarios, fixed seeds; a regression of any figure fails the suite.
find_package(nlohmann_json 3 REQUIRED)

# afrlio_add_regression(NAME name SOURCE file.cpp LABELS ...): a test that runs the afrlio binary.
function(afrlio_add_regression)
  cmake_parse_arguments(R "" "NAME;SOURCE" "LABELS" ${ARGN})
  afrlio_add_test(NAME ${R_NAME}
    SOURCES ${R_SOURCE}
    LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
    LABELS ${R_LABELS} TIMEOUT 900)
  target_include_directories(${R_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(${R_NAME} afrlio)
endfunction()

afrlio_add_regression(NAME regression_smoke_table SOURCE test_paper_smoke.cpp LABELS scenario)
afrlio_add_regression(NAME regression_tunnel_gps SOURCE test_tunnel_gps.cpp LABELS scenario slow)
afrlio_add_regression(NAME regression_tunnel_gps_long SOURCE test_tunnel_gps_long.cpp LABELS scenario slow)
