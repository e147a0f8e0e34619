# bl_render: the GL renderer and CPU picking. GL only - no ImGui, no SDL.
add_library(bl_render STATIC
  camera.cpp
  picking.cpp
  renderer.cpp
  scene_view.cpp
)
target_include_directories(bl_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bl_render PUBLIC bl_core)
if(NOT EMSCRIPTEN)
  if(TARGET bl::gl)
    target_link_libraries(bl_render PUBLIC bl::gl)
  else()
    find_package(OpenGL REQUIRED)
    target_link_libraries(bl_render PUBLIC OpenGL::GL)
  endif()
endif()
