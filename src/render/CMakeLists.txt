# bl_view: camera, CPU picking, the transform gizmo's maths and the live surface's GPU vertex
# pattern — pure geometry, no GL (the unit tests link it).
add_library(bl_view STATIC
  camera.cpp
  gizmo.cpp
  picking.cpp
  slot_grid.cpp
)
target_include_directories(bl_view PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bl_view PUBLIC bl_core)

if(NOT BL_BUILD_APP)
  return()
endif()

# bl_render: the GL renderer. GL only - no ImGui, no SDL.
add_library(bl_render STATIC
  mesh_buffers.cpp
  renderer.cpp
  scene_view.cpp
)
target_link_libraries(bl_render PUBLIC bl_view)
if(NOT EMSCRIPTEN)
  if(TARGET bl::gl)
    target_link_libraries(bl_render PUBLIC bl::gl)
  else()
    find_package(OpenGL REQUIRED)
    target_link_libraries(bl_render PUBLIC OpenGL::GL)
  endif()
endif()
