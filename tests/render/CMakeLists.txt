# Offscreen rendered images (tools/render): pixels checked through the renderer's own transforms,
# input errors, determinism, the `afrlio render` command, and the render-time benchmark.
afrlio_add_test(NAME test_render
  SOURCES test_trajectory_image.cpp test_map_details.cpp test_scene_timeline.cpp test_render_inputs.cpp
          test_primitives.cpp test_run_writer.cpp run_folder.cpp
  LIBS afrlio_tools
  LABELS unit TIMEOUT 300)
target_include_directories(test_render PRIVATE ${PROJECT_SOURCE_DIR})

afrlio_add_test(NAME test_render_scenarios
  SOURCES test_render_scenarios.cpp run_folder.cpp
  LIBS afrlio_tools
  LABELS scenario TIMEOUT 300)
target_include_directories(test_render_scenarios PRIVATE ${PROJECT_SOURCE_DIR})

afrlio_add_test(NAME test_render_cli
  SOURCES test_render_cli.cpp run_folder.cpp
  LIBS afrlio_tools
  LABELS unit TIMEOUT 120)
target_include_directories(test_render_cli PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_render_cli afrlio)

afrlio_add_benchmark(NAME bench_render SOURCES bench_render.cpp run_folder.cpp LIBS afrlio_tools)
if(TARGET bench_render)
  target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR})
endif()
