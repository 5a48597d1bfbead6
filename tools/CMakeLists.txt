# Scenario loading (the only YAML parser), evaluation, writers, rendering and the afrlio program.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io)

file(GLOB_RECURSE AFRLIO_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM AFRLIO_TOOLS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(afrlio_tools STATIC ${AFRLIO_TOOLS_SOURCES})
target_link_libraries(afrlio_tools PUBLIC afrlio_sim afrlio_sensors afrlio_fusion
                      nlohmann_json::nlohmann_json CLI11::CLI11
                      PRIVATE yaml-cpp ${PCL_LIBRARIES})
target_include_directories(afrlio_tools SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(afrlio_tools PRIVATE ${PCL_DEFINITIONS})
target_compile_definitions(afrlio_tools PUBLIC
  AFRLIO_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  AFRLIO_INSTALL_ASSETS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/afrlio/assets")
afrlio_target_options(afrlio_tools)
# Offscreen rendering (tools/render): OSMesa's software OpenGL (no display, no GPU), FreeType
# for text and libpng for the files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Freetype REQUIRED)
find_package(PNG REQUIRED)
target_link_libraries(afrlio_tools PRIVATE PkgConfig::OSMESA Freetype::Freetype PNG::PNG)

add_executable(afrlio main.cpp)
target_link_libraries(afrlio PRIVATE afrlio_tools)
afrlio_target_options(afrlio)
# The binary lands at build/afrlio.
set_target_properties(afrlio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS afrlio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
