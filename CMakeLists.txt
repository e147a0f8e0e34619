cmake_minimum_required(VERSION 3.20)
project(Bricklayer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BL_BUILD_APP "Build the editor (SDL2 + Dear ImGui)" ON)
option(BL_BUILD_TESTS "Build the unit tests (native only)" ON)
option(BL_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)

if(EMSCRIPTEN)
  set(BL_BUILD_TESTS OFF)
  # Header-only dependencies from Debian, through a folder that holds only them
  # (never /usr/include itself: glibc headers would shadow Emscripten's).
  set(BL_WASM_INCLUDE ${CMAKE_BINARY_DIR}/wasm-include)
  file(MAKE_DIRECTORY ${BL_WASM_INCLUDE})
  foreach(dep glm nlohmann tiny_obj_loader.h tiny_gltf.h fmt fast_float stb)
    if(NOT EXISTS ${BL_WASM_INCLUDE}/${dep})
      file(CREATE_LINK /usr/include/${dep} ${BL_WASM_INCLUDE}/${dep} SYMBOLIC)
    endif()
  endforeach()
  include_directories(SYSTEM ${BL_WASM_INCLUDE})
else()
  find_package(glm REQUIRED)
  find_package(nlohmann_json REQUIRED)
endif()

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wno-unused-parameter)
endif()

if(BL_BUILD_APP)
  include(cmake/ThirdParty.cmake)
endif()

add_subdirectory(src)
if(BL_BUILD_APP AND EMSCRIPTEN AND TARGET bricklayer)
  bl_web_site(bricklayer)  # build/web: bricklayer.js/.wasm + index.html + web/*.js
  add_dependencies(bl_web_version bricklayer-export)  # the export worker's wasm is part of the site
  # The benchmark compiled to wasm and run under node (tools/bench pipeline): the same code as the
  # native bl_bench, so that wasm / native compares the same work. Built only on request.
  add_executable(bl_bench_wasm EXCLUDE_FROM_ALL tests/bench/bench_core.cpp)
  target_link_libraries(bl_bench_wasm PRIVATE bl_core bl_io)
  target_link_options(bl_bench_wasm PRIVATE -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sENVIRONMENT=node)
endif()
if(BL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
