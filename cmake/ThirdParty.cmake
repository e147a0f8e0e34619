# Third-party targets of the editor app (included from the top-level CMakeLists.txt when
# BL_BUILD_APP is on). Every app target links only these names:
#
#   bl::sdl2   SDL2.   native: Debian's libsdl2 (pkg-config sdl2).
#                      wasm:   SDL2 2.26.5 built from the Debian source package into
#                              build/deps/sdl2-wasm/libSDL2.a by tools/lib/build-sdl2-wasm.sh
#                              (no -sUSE_SDL: that port downloads from the internet).
#   bl::imgui  Dear ImGui 1.86 core + the SDL2 and OpenGL3 backends.
#                      native: Debian's libimgui.a (pkg-config imgui); it already holds
#                              imgui_impl_sdl.o and imgui_impl_opengl3.o (checked with nm),
#                              so no backend is compiled here.
#                      wasm:   compiled from build/deps/src/imgui (Debian source; its imstb_*.h
#                              are present) with -DIMGUI_IMPL_OPENGL_ES3 (WebGL2).
#              Includes that work on both: <imgui.h>, <imgui_impl_sdl.h>, <imgui_impl_opengl3.h>.
#              On wasm call ImGui_ImplOpenGL3_Init("#version 300 es"), natively "#version 330 core".
#   bl::gl     native: OpenGL::GL (libGL).  wasm: nothing (WebGL2 comes with the link flags);
#              include <GLES3/gl3.h> under __EMSCRIPTEN__.
#
#   BL_WEB_LINK_FLAGS  (wasm only) link options of the `bricklayer` executable:
#              target_link_options(bricklayer PRIVATE ${BL_WEB_LINK_FLAGS})
#              It embeds examples/spaceship.brl as /examples/spaceship.brl (virtual FS; the path
#              is also in BL_WEB_START_FILE) and exports the JS API of src/app/web/js_api.h.
#   bl_web_site(<target>)  (wasm only; called by the top-level CMakeLists.txt after src/):
#              puts <target>.js/.wasm into ${CMAKE_BINARY_DIR} (build/web) next to index.html
#              (from shell/), web/*.js, examples/ and icons/ (tools/lib/make_icons.py) — that
#              folder is the static site — and writes its version, sw-version.js, last
#              (tools/lib/site_version.py).
include_guard(GLOBAL)

set(BL_DEPS_DIR ${PROJECT_SOURCE_DIR}/build/deps CACHE PATH "Third-party sources and builds (git-ignored)")
set(BL_IMGUI_SRC ${BL_DEPS_DIR}/src/imgui)
set(BL_SDL2_SRC ${BL_DEPS_DIR}/src/sdl2)

if(EMSCRIPTEN)
  # The core reports command errors by throwing inside Editor::run and catching them there
  # (commands.cpp); the JS API catches what escapes (js_api.cpp). Emscripten's default
  # (DISABLE_EXCEPTION_CATCHING=1) turns every throw into an abort, so the web executable is
  # linked with -fexceptions (JS-based exceptions; the frozen Debian cache has libc++-except.a,
  # no wasm-EH variant). Only those two files are *compiled* with it (src/CMakeLists.txt,
  # src/app/CMakeLists.txt): everywhere else it made the code 25-100 % slower and the wasm 40 %
  # bigger (core benchmarks under node, measured). Nothing else throws; a throw passing through
  # code built without it still reaches the catch, it only skips destructors on the way.

  # ---- SDL2 (wasm) ----
  set(BL_SDL2_WASM_DIR ${BL_DEPS_DIR}/sdl2-wasm)
  if(NOT EXISTS ${BL_SDL2_WASM_DIR}/libSDL2.a)
    message(STATUS "Building SDL2 for wasm (tools/lib/build-sdl2-wasm.sh)")
    execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/tools/lib/build-sdl2-wasm.sh
                    RESULT_VARIABLE _bl_sdl_rc)
    if(NOT _bl_sdl_rc EQUAL 0)
      message(FATAL_ERROR "tools/lib/build-sdl2-wasm.sh failed (${_bl_sdl_rc})")
    endif()
  endif()
  add_library(bl_sdl2 STATIC IMPORTED GLOBAL)
  set_target_properties(bl_sdl2 PROPERTIES
    IMPORTED_LOCATION ${BL_SDL2_WASM_DIR}/libSDL2.a
    INTERFACE_INCLUDE_DIRECTORIES ${BL_SDL2_WASM_DIR}/include)
  add_library(bl::sdl2 ALIAS bl_sdl2)

  # ---- Dear ImGui (wasm, from source) ----
  if(NOT EXISTS ${BL_IMGUI_SRC}/imgui.cpp)
    message(FATAL_ERROR "No imgui source in ${BL_IMGUI_SRC}: run `source tools/lib/deps.sh && deps_web`")
  endif()
  add_library(bl_imgui STATIC
    ${BL_IMGUI_SRC}/imgui.cpp
    ${BL_IMGUI_SRC}/imgui_draw.cpp
    ${BL_IMGUI_SRC}/imgui_tables.cpp
    ${BL_IMGUI_SRC}/imgui_widgets.cpp
    ${BL_IMGUI_SRC}/imgui_demo.cpp
    ${BL_IMGUI_SRC}/backends/imgui_impl_sdl.cpp
    ${BL_IMGUI_SRC}/backends/imgui_impl_opengl3.cpp)
  target_include_directories(bl_imgui SYSTEM PUBLIC ${BL_IMGUI_SRC} ${BL_IMGUI_SRC}/backends)
  # ImGui's checks (IM_ASSERT) stay on in the web build and report by name (src/ui/imgui_config.h);
  # PUBLIC, so that ImGui and every file that includes imgui.h agree.
  target_compile_definitions(bl_imgui PUBLIC IMGUI_IMPL_OPENGL_ES3
    "IMGUI_USER_CONFIG=\"${PROJECT_SOURCE_DIR}/src/ui/imgui_config.h\"")
  target_compile_options(bl_imgui PRIVATE -w)
  # Its GL state reads that WebGL answers only after a round trip (src/ui/imgui_gl_queries.h).
  set_source_files_properties(${BL_IMGUI_SRC}/backends/imgui_impl_opengl3.cpp PROPERTIES
    COMPILE_OPTIONS "-include;${PROJECT_SOURCE_DIR}/src/ui/imgui_gl_queries.h")
  target_link_libraries(bl_imgui PUBLIC bl_sdl2)
  add_library(bl::imgui ALIAS bl_imgui)

  # ---- GL (wasm: WebGL2 through Emscripten's GLES3 headers; nothing to link) ----
  add_library(bl_gl INTERFACE)
  add_library(bl::gl ALIAS bl_gl)

  # ---- link flags of the web executable ----
  set(BL_WEB_START_FILE /examples/spaceship.brl)
  set(BL_WEB_EXPORTED_FUNCTIONS
    _main _malloc _free
    _bl_run _bl_load _bl_export _bl_export_job _bl_export_data _bl_export_size _bl_export_release _bl_stats _bl_undo _bl_redo
    _bl_widget_rects _bl_field_at _bl_debug _bl_set_build_step_cap _bl_set_settle_ms _bl_set_control_size _bl_field_edit _bl_free _bl_file_buffer _bl_file_picked _bl_status _bl_state _bl_show_message
    _bl_autosave_begin _bl_autosave_step _bl_autosave_data _bl_autosave_size
    _bl_background_export_progress _bl_background_export_done)
  string(REPLACE ";" "," _bl_exp "${BL_WEB_EXPORTED_FUNCTIONS}")
  set(BL_WEB_LINK_FLAGS
    -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2
    -sALLOW_MEMORY_GROWTH=1
    -fexceptions
    -sEXPORTED_FUNCTIONS=${_bl_exp}
    -sEXPORTED_RUNTIME_METHODS=ccall,cwrap,UTF8ToString,stringToUTF8,lengthBytesUTF8,HEAPU8
    -sENVIRONMENT=web
    "SHELL:--embed-file ${PROJECT_SOURCE_DIR}/examples@/examples")
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/examples)
    list(REMOVE_ITEM BL_WEB_LINK_FLAGS "SHELL:--embed-file ${PROJECT_SOURCE_DIR}/examples@/examples")
  endif()
  # -DBL_WASM_PROFILING=ON keeps function names in the wasm, for Chromium's profiler
  # (tools/bench profile; tests/bench/profile.mjs).
  option(BL_WASM_PROFILING "keep function names in the wasm (--profiling-funcs)" OFF)
  if(BL_WASM_PROFILING)
    list(APPEND BL_WEB_LINK_FLAGS --profiling-funcs)
  endif()

  # The static site: <target>.js + .wasm, index.html, web/*.js in ${CMAKE_BINARY_DIR}.
  function(bl_web_site target)
    set_target_properties(${target} PROPERTIES
      SUFFIX ".js"
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    file(GLOB _bl_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.brl)
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${_bl_examples})
    # Always run (cheap): shell/* -> site root, web/* -> site/web/.
    add_custom_target(bl_web_assets ALL
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/shell ${PROJECT_SOURCE_DIR}/web ${PROJECT_SOURCE_DIR}/examples
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/shell ${CMAKE_BINARY_DIR}
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/web ${CMAKE_BINARY_DIR}/web
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/examples ${CMAKE_BINARY_DIR}/examples
      COMMENT "Copying shell/ and web/ into the static site ${CMAKE_BINARY_DIR}"
      VERBATIM)
    # The web app's icons, drawn by a script (it is their source; git holds no images).
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(_bl_icons ${CMAKE_BINARY_DIR}/icons/icon.svg ${CMAKE_BINARY_DIR}/icons/icon-192.png
                  ${CMAKE_BINARY_DIR}/icons/icon-512.png ${CMAKE_BINARY_DIR}/icons/icon-maskable-512.png)
    add_custom_command(OUTPUT ${_bl_icons}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/lib/make_icons.py ${CMAKE_BINARY_DIR}/icons
      DEPENDS ${PROJECT_SOURCE_DIR}/tools/lib/make_icons.py
      COMMENT "Drawing the web app's icons"
      VERBATIM)
    add_custom_target(bl_web_icons ALL DEPENDS ${_bl_icons})
    # Last, every build (cheap): sw-version.js, the site's version and the hash of each file
    # the service worker keeps offline, so that any change gives the browser a new version.
    add_custom_target(bl_web_version ALL
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/lib/site_version.py ${CMAKE_BINARY_DIR}
      COMMENT "Writing the site's version (sw-version.js)"
      VERBATIM)
    add_dependencies(bl_web_version ${target} bl_web_assets bl_web_icons)
  endfunction()
else()
  find_package(PkgConfig REQUIRED)
  # ---- SDL2 (native, Debian) ----
  pkg_check_modules(BL_PC_SDL2 REQUIRED IMPORTED_TARGET GLOBAL sdl2)
  add_library(bl_sdl2 INTERFACE)
  target_link_libraries(bl_sdl2 INTERFACE PkgConfig::BL_PC_SDL2)
  add_library(bl::sdl2 ALIAS bl_sdl2)

  # ---- Dear ImGui (native, Debian's libimgui.a incl. the SDL2/OpenGL3 backends) ----
  pkg_check_modules(BL_PC_IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
  add_library(bl_imgui INTERFACE)
  target_include_directories(bl_imgui SYSTEM INTERFACE /usr/include/imgui/backends)
  target_link_libraries(bl_imgui INTERFACE PkgConfig::BL_PC_IMGUI bl_sdl2 ${CMAKE_DL_LIBS})
  add_library(bl::imgui ALIAS bl_imgui)

  # ---- GL (native: libGL, desktop GL 3.3 core) ----
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED)
  add_library(bl_gl INTERFACE)
  target_link_libraries(bl_gl INTERFACE OpenGL::GL)
  add_library(bl::gl ALIAS bl_gl)

  set(BL_WEB_LINK_FLAGS "")
  function(bl_web_site target)
  endfunction()
endif()
