afrlio_add_test(NAME test_bridge SOURCES test_bridge.cpp LIBS afrlio_tools)
afrlio_add_test(NAME test_simulate_cli SOURCES test_simulate_cli.cpp LIBS afrlio_tools)
add_dependencies(test_simulate_cli afrlio)
