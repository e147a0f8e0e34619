# io: file formats (BRL, OBJ/MTL, STL, glTF); bytes in, bytes out, no file system access.
add_library(bl_io STATIC
  brl.cpp
  obj.cpp
  stl.cpp
  gltf.cpp
  formats.cpp
)
target_link_libraries(bl_io PUBLIC bl_core)
if(NOT EMSCRIPTEN)
  # tinyobjloader is header-only (tiny_obj_loader.h in /usr/include on Debian); under
  # Emscripten the top CMakeLists puts it in an include folder of its own.
  find_path(TINYOBJ_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
  target_include_directories(bl_io PRIVATE ${TINYOBJ_INCLUDE_DIR})
endif()
