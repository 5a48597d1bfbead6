# The IESKF core: state, propagation, iterated update, measurement models, the voxel map.
add_library(afrlio_ieskf_test_support STATIC synthetic_scene.cpp)
target_link_libraries(afrlio_ieskf_test_support PUBLIC afrlio_measurements)
target_include_directories(afrlio_ieskf_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
afrlio_target_options(afrlio_ieskf_test_support)

afrlio_add_test(NAME test_ieskf_jacobians
  SOURCES test_jacobians.cpp
  LIBS afrlio_fusion)

afrlio_add_test(NAME test_ieskf_propagation
  SOURCES test_propagation.cpp
  LIBS afrlio_fusion)

afrlio_add_test(NAME test_ieskf_update
  SOURCES test_update.cpp
  LIBS afrlio_fusion afrlio_ieskf_test_support)

afrlio_add_test(NAME test_ieskf_voxel_map
  SOURCES test_voxel_map.cpp test_voxel_map_knn.cpp
  LIBS afrlio_fusion afrlio_ieskf_test_support)

afrlio_add_test(NAME test_ieskf_degeneracy_evidence
  SOURCES test_degeneracy_evidence.cpp
  LIBS afrlio_fusion)

afrlio_add_test(NAME test_ieskf_initialization
  SOURCES test_initialization.cpp
  LIBS afrlio_fusion)

# Map update + kNN per scan against rebuilding a kd-tree (nanoflann) per scan; the LiDAR update.
afrlio_add_benchmark(NAME bench_ieskf_map
  SOURCES bench_map.cpp
  LIBS afrlio_fusion afrlio_ieskf_test_support)

afrlio_add_benchmark(NAME bench_ieskf_update
  SOURCES bench_update.cpp
  LIBS afrlio_fusion afrlio_ieskf_test_support)

# The front end's per-frame shortcuts (voxel counts, reused feature buffers, coarse scan cells,
# the shared plane fit) against the long way.
afrlio_add_test(NAME test_ieskf_front_end_buffers
  SOURCES test_front_end_buffers.cpp
  LIBS afrlio_fusion)
