# Pre-processing (issue 5) against the real simulator's labels; the scenario loader comes from
# tests/sensors_world (afrlio_test_scenario).
afrlio_add_test(NAME preprocess_world SOURCES test_preprocess_world.cpp
                LIBS afrlio_test_scenario afrlio_fusion LABELS scenario TIMEOUT 600)
afrlio_add_benchmark(NAME bench_preprocess_world SOURCES bench_preprocess_world.cpp
                     LIBS afrlio_test_scenario afrlio_fusion)
