# bl_ui: every ImGui panel - the only target that includes imgui.h.
add_library(bl_ui STATIC
  editor_ui.cpp
  export_dialog.cpp
  gizmo_input.cpp
  imgui_host.cpp
  item_labels.cpp
  panels.cpp
  shortcuts.cpp
  toolbars.cpp
  view_input.cpp
)
target_include_directories(bl_ui PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bl_ui PUBLIC bl_render bl_session bl::imgui bl::sdl2)
