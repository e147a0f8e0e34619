# Layers, lowest first; each links only the ones below it.

# core: the geometry kernel, no GL/SDL/ImGui/browser/file I/O.
add_library(bl_core STATIC
  core/types.cpp
  core/base64.cpp
  core/look/atlas.cpp
  core/look/materials.cpp
  core/grid/cube_grid.cpp
  core/shell/shell.cpp
  core/mesh/poly_mesh.cpp
  core/mesh/mesh_ops.cpp
  core/mesh/normals.cpp
  core/subdiv/topology.cpp
  core/subdiv/rules.cpp
  core/subdiv/refine.cpp
  core/subdiv/subdivide.cpp
  core/subdiv/live_surface.cpp
  core/edit/history.cpp
  core/edit/selection.cpp
  core/edit/editor.cpp
  core/edit/symmetry.cpp
  core/edit/commands.cpp
  core/edit/paint.cpp
  core/edit/entities.cpp
)
target_include_directories(bl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(EMSCRIPTEN)
  # The command handlers throw and catch inside Editor::run (see cmake/ThirdParty.cmake).
  set_source_files_properties(core/edit/commands.cpp PROPERTIES COMPILE_OPTIONS -fexceptions)
endif()
if(NOT EMSCRIPTEN)
  target_link_libraries(bl_core PUBLIC glm::glm nlohmann_json::nlohmann_json)
endif()

add_subdirectory(io)
add_subdirectory(session)
if(NOT EMSCRIPTEN)
  add_subdirectory(cli)
endif()
add_subdirectory(render)  # bl_view (camera, picking) always; the GL renderer with the app
if(BL_BUILD_APP)
  add_subdirectory(ui)
  add_subdirectory(app)
endif()
