# compare / montecarlo (tools/run): statistics, the process pool, progress, batches of runs
# against a stand-in `afrlio run`, the tables, and the two commands end to end on demo.yaml.
# The statistics / pool / progress executable compiles its few sources itself, so it builds even
# when the rest of afrlio_tools is in flux.
find_package(nlohmann_json 3 REQUIRED)
afrlio_add_test(NAME test_run_tools_core
  SOURCES test_summary_stats.cpp test_process_pool.cpp test_progress.cpp
          ${PROJECT_SOURCE_DIR}/tools/run/summary_stats.cpp
          ${PROJECT_SOURCE_DIR}/tools/run/process_pool.cpp
          ${PROJECT_SOURCE_DIR}/tools/run/progress.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS unit TIMEOUT 60)
target_include_directories(test_run_tools_core PRIVATE ${PROJECT_SOURCE_DIR})

afrlio_add_test(NAME test_run_tools_batch
  SOURCES test_run_batch.cpp test_compare_table.cpp test_switch_scoring.cpp
  LIBS afrlio_tools
  LABELS unit TIMEOUT 60)
target_include_directories(test_run_tools_batch PRIVATE ${PROJECT_SOURCE_DIR})

afrlio_add_test(NAME test_run_tools_cli
  SOURCES test_batch_cli.cpp
  LIBS afrlio_tools
  LABELS unit TIMEOUT 120)
target_include_directories(test_run_tools_cli PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_run_tools_cli afrlio)

afrlio_add_test(NAME test_run_determinism
  SOURCES test_run_determinism.cpp
  LIBS afrlio_tools
  LABELS scenario TIMEOUT 120)
target_include_directories(test_run_determinism PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_run_determinism afrlio)
