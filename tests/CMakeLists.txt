find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test support: paths to test models, the G-code reader checks, mesh builders.
add_library(curvy_test_support STATIC
  common/test_support.cpp
)
target_include_directories(curvy_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(curvy_test_support PUBLIC curvy_flags curvy_mesh curvy_gcode GTest::gtest)
target_compile_definitions(curvy_test_support PUBLIC
  CURVY_SHARED_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models"
  CURVY_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  CURVY_CLI_PATH="$<TARGET_FILE:curvy>")

# curvy_add_test(name SOURCES... LIBS...)
function(curvy_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE curvy_test_support ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(mesh)
add_subdirectory(io)
add_subdirectory(settings)
add_subdirectory(slicing)
add_subdirectory(path)
add_subdirectory(print)
add_subdirectory(gcode)
add_subdirectory(support)
add_subdirectory(toolpath)
add_subdirectory(analysis)
add_subdirectory(integration)
add_subdirectory(saliency)
add_subdirectory(quality)
add_subdirectory(orient)
add_subdirectory(render)
add_subdirectory(pipeline)
add_subdirectory(goldens)
add_subdirectory(inject)
if(CURVY_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
