# The back end (issue 7): Ceres factors, the chi-square gate, the alignment, the tunnel scenario.
# The factor tests include the private factor headers, so they link Ceres themselves.
find_package(Ceres REQUIRED)

afrlio_add_test(NAME test_pose_graph_factors SOURCES test_pose_graph_factors.cpp
                LIBS afrlio_fusion Ceres::ceres)
afrlio_add_test(NAME test_pose_graph_window SOURCES test_pose_graph_window.cpp LIBS afrlio_fusion)
afrlio_add_test(NAME test_pose_graph_covariance SOURCES test_pose_graph_covariance.cpp
                LIBS afrlio_fusion)
afrlio_add_test(NAME test_pose_graph_smoothing SOURCES test_pose_graph_smoothing.cpp
                LIBS afrlio_fusion)
afrlio_add_test(NAME test_gps_gate SOURCES test_gps_gate.cpp LIBS afrlio_fusion)
afrlio_add_test(NAME test_gps_alignment SOURCES test_gps_alignment.cpp LIBS afrlio_fusion)
afrlio_add_test(NAME test_pose_graph_backend SOURCES test_pose_graph_backend.cpp LIBS afrlio_fusion)
afrlio_add_test(NAME test_gps_tunnel SOURCES test_gps_tunnel.cpp LIBS afrlio_fusion TIMEOUT 300
                LABELS scenario slow)
afrlio_add_benchmark(NAME bench_pose_graph SOURCES bench_pose_graph.cpp LIBS afrlio_fusion)
