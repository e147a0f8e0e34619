# bricklayer-cli: convert, edit (the editor's commands, through bl_session) and inspect models (native only).
add_executable(bricklayer-cli main.cpp huge_pages.cpp)
target_link_libraries(bricklayer-cli PRIVATE bl_session bl_io bl_core)
set_target_properties(bricklayer-cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
