# The editor executable `bricklayer`: native (build/<dir>/bricklayer) and, with the platform's
# link flags (BL_WEB_LINK_FLAGS from cmake/ThirdParty.cmake), the web build.
set(BL_APP_SOURCES main.cpp app.cpp input_script.cpp web/js_api.cpp)
if(EMSCRIPTEN)
  list(APPEND BL_APP_SOURCES web/browser_files.cpp)
else()
  list(APPEND BL_APP_SOURCES web/browser_files_native.cpp)
endif()
add_executable(bricklayer ${BL_APP_SOURCES})
target_include_directories(bricklayer PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bricklayer PRIVATE bl_ui bl_render bl_session bl::imgui bl::sdl2 bl::gl)
target_compile_definitions(bricklayer PRIVATE BL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(EMSCRIPTEN)
  # The JS API catches whatever escapes a call (see cmake/ThirdParty.cmake).
  # main.cpp catches an allocation that fails in a frame; only files compiled with -fexceptions
  # can catch (elsewhere a try block is compiled as if nothing could throw).
  set_source_files_properties(web/js_api.cpp main.cpp PROPERTIES COMPILE_OPTIONS -fexceptions)
  target_link_options(bricklayer PRIVATE ${BL_WEB_LINK_FLAGS})
else()
  # Put the binary at build/<dir>/bricklayer.
  set_target_properties(bricklayer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# The export worker's wasm (web only): bricklayer-export.js/.wasm beside the editor's, loaded by
# web/bricklayer-export-worker.js in a Web Worker (File > Export writes there; see docs/web.md).
if(EMSCRIPTEN)
  add_executable(bricklayer-export web/export_worker.cpp)
  target_include_directories(bricklayer-export PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(bricklayer-export PRIVATE bl_session)
  target_link_options(bricklayer-export PRIVATE
    -sMODULARIZE=1 -sEXPORT_NAME=BricklayerExport -sENVIRONMENT=worker
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
    -sEXPORTED_FUNCTIONS=_malloc,_free,_bl_job_run,_bl_job_error,_bl_job_file_count,_bl_job_file_name,_bl_job_file_data,_bl_job_file_size,_bl_job_clear
    -sEXPORTED_RUNTIME_METHODS=UTF8ToString,HEAPU8)
  set_target_properties(bricklayer-export PROPERTIES SUFFIX ".js" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
