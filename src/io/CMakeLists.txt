# io: file formats (BRL, OBJ/MTL, STL, glTF, 3MF, FBX; glTF import through tinygltf, libtinygltf-dev); bytes in, bytes out, no file system access.
add_library(bl_io STATIC
  brl.cpp
  obj.cpp
  stl.cpp
  gltf.cpp
  threemf.cpp
  zip_writer.cpp
  gltf_read.cpp
  fbx.cpp
  formats.cpp
)
target_link_libraries(bl_io PUBLIC bl_core)
# Numbers as text (io_util.h): {fmt} (libfmt-dev) header-only, so neither build links libfmt,
# and fast_float (libfast-float-dev, header-only).
target_compile_definitions(bl_io PRIVATE FMT_HEADER_ONLY)
if(NOT EMSCRIPTEN)
  # tinyobjloader, tinygltf, {fmt} and fast_float are header-only (in /usr/include on Debian); under
  # Emscripten the top CMakeLists puts them in an include folder of their own.
  find_path(TINYOBJ_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
  find_path(FMT_INCLUDE_DIR fmt/format.h REQUIRED)
  find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)
  find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
  target_include_directories(bl_io PRIVATE ${TINYOBJ_INCLUDE_DIR} ${FMT_INCLUDE_DIR} ${FAST_FLOAT_INCLUDE_DIR} ${TINYGLTF_INCLUDE_DIR})
endif()
