# Unit tests: every tests/unit/*.cpp goes into one Catch2 binary, run through CTest.
find_package(Catch2 REQUIRED)
file(GLOB BL_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(bl_tests ${BL_UNIT_TEST_SOURCES})
target_link_libraries(bl_tests PRIVATE bl_core bl_io bl_session bl_view Catch2::Catch2)
target_compile_definitions(bl_tests PRIVATE BL_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                                            BL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
include(Catch)
catch_discover_tests(bl_tests)

# Reference Catch-Clark: OpenSubdiv (libosd-dev) as the independent implementation.
find_library(OSD_CPU osdCPU)
if(OSD_CPU)
  target_link_libraries(bl_tests PRIVATE ${OSD_CPU})
  target_compile_definitions(bl_tests PRIVATE BL_HAVE_OPENSUBDIV=1)
endif()

# Exports checked by independent tools (admesh, gltf-validator) and the CLI's behaviour.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/exports/CMakeLists.txt)
  add_subdirectory(exports)
endif()

# Benchmarks (tools/bench): not a test, never timed in tests.
add_executable(bl_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_core.cpp)
target_link_libraries(bl_bench PRIVATE bl_core bl_io)
if(OSD_CPU)
  target_link_libraries(bl_bench PRIVATE ${OSD_CPU})
  target_compile_definitions(bl_bench PRIVATE BL_HAVE_OPENSUBDIV=1)
  # The CLI's yardstick: the same OBJ-to-OBJ conversion on OpenSubdiv (tools/bench 5 cli).
  add_executable(bl_osd_convert ${CMAKE_CURRENT_SOURCE_DIR}/bench/osd_convert.cpp)
  target_link_libraries(bl_osd_convert PRIVATE ${OSD_CPU})
endif()
