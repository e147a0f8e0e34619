# Exports checked by independent tools: every example at subdivision levels 0, 1, 2 is
# converted by bricklayer-cli and checked with the Khronos glTF validator (node), admesh
# (STL, `admesh -e` only: it never repairs), lib3mf (3MF, through check_3mf) and the CLI's own
# `info` (OBJ re-imported).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(BL_NODE node)
find_program(BL_ADMESH admesh)
set(BL_NODE_MODULES ${PROJECT_SOURCE_DIR}/tests/node_modules)
set(BL_EXPORT_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_export.py)
set(BL_EXPORT_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

# check_3mf reads a 3MF file with lib3mf (Debian's lib3mf-dev, 1.8) and prints what it found.
# Only lib3MF.so is linked: its pkg-config file also names -lzip and -lz, whose -dev packages
# the library itself does not need.
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf)
find_library(LIB3MF_LIBRARY 3MF)
if(LIB3MF_INCLUDE_DIR AND LIB3MF_LIBRARY)
  add_executable(check_3mf ${CMAKE_CURRENT_SOURCE_DIR}/check_3mf.cpp)
  target_include_directories(check_3mf PRIVATE ${LIB3MF_INCLUDE_DIR})
  target_link_libraries(check_3mf PRIVATE ${LIB3MF_LIBRARY} nlohmann_json::nlohmann_json)
  set(BL_CHECK_3MF $<TARGET_FILE:check_3mf>)
else()
  message(STATUS "lib3mf not found (Debian lib3mf-dev): the 3MF export checks will fail")
  set(BL_CHECK_3MF "")
endif()

# ... and a model of edge and corner contacts, whose split vertices must survive every export, and
# one of entity cubes touched by cubes and by each other (tests/data/entities.brl, written by
# `bricklayer-cli apply examples/chair.brl tests/data/entities.brl tests/data/entities.json`).
file(GLOB BL_EXAMPLE_MODELS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.brl)
list(APPEND BL_EXAMPLE_MODELS ${PROJECT_SOURCE_DIR}/tests/data/contacts.brl ${PROJECT_SOURCE_DIR}/tests/data/entities.brl
     ${PROJECT_SOURCE_DIR}/tests/data/textured.brl)
foreach(model_file ${BL_EXAMPLE_MODELS})
  get_filename_component(model ${model_file} NAME_WE)
  foreach(level 0 1 2)
    set(kinds info glb gltf stl stl-ascii obj 3mf)
    if(level EQUAL 0)
      list(APPEND kinds stl-scaled brl stl-zup stl-mm gltf-mm obj-linear)
    endif()
    foreach(kind ${kinds})
      add_test(NAME export.${model}.L${level}.${kind}
               COMMAND ${Python3_EXECUTABLE} ${BL_EXPORT_CHECK}
                       --cli $<TARGET_FILE:bricklayer-cli> --model ${model_file} --level ${level} --kind ${kind}
                       --out ${BL_EXPORT_OUT} --node "${BL_NODE}" --admesh "${BL_ADMESH}"
                       --node-modules ${BL_NODE_MODULES} --check-3mf "${BL_CHECK_3MF}"
                       --validator ${CMAKE_CURRENT_SOURCE_DIR}/validate-gltf.mjs)
      set_tests_properties(export.${model}.L${level}.${kind} PROPERTIES LABELS exports TIMEOUT 120)
    endforeach()
  endforeach()
endforeach()

# FBX read back by an independent reader, three.js's FBXLoader (node), against the GLB of the same model.
# (Not the models with materials: the FBX writer does not write them yet, the GLB does.)
foreach(model_file ${BL_EXAMPLE_MODELS})
  get_filename_component(model ${model_file} NAME_WE)
  if(model STREQUAL "lantern-house" OR model STREQUAL "textured")
    continue()
  endif()
  foreach(level 0 1)
    add_test(NAME export.${model}.L${level}.fbx
             COMMAND ${BL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/check-fbx.mjs --cli $<TARGET_FILE:bricklayer-cli>
                     --model ${model_file} --level ${level} --out ${BL_EXPORT_OUT}/fbx)
    set_tests_properties(export.${model}.L${level}.fbx PROPERTIES LABELS exports TIMEOUT 120)
  endforeach()
endforeach()

# The CLI's behaviour on bad input: non-zero exit and exactly one line on stderr.
add_test(NAME cli.errors
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_errors.py
                 --cli $<TARGET_FILE:bricklayer-cli> --out ${BL_EXPORT_OUT}/cli-errors
                 --examples ${PROJECT_SOURCE_DIR}/examples --data ${PROJECT_SOURCE_DIR}/tests/data)
set_tests_properties(cli.errors PROPERTIES LABELS exports TIMEOUT 60)

# Session (load/export through the editor): its own Catch2 binary, since bl_tests links
# only bl_core and bl_io.
add_executable(bl_session_tests ${CMAKE_CURRENT_SOURCE_DIR}/test_session.cpp)
target_link_libraries(bl_session_tests PRIVATE bl_session Catch2::Catch2)
target_compile_definitions(bl_session_tests PRIVATE BL_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                                                    BL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
catch_discover_tests(bl_session_tests TEST_PREFIX "session: ")

# bricklayer-cli apply and help commands, run as a process and checked against the registry and
# the BRL files it writes: its own Catch2 binary, linking what it reads back with (bl_session).
add_executable(bl_cli_tests ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.cpp)
target_link_libraries(bl_cli_tests PRIVATE bl_session Catch2::Catch2)
add_dependencies(bl_cli_tests bricklayer-cli)
file(MAKE_DIRECTORY ${BL_EXPORT_OUT}/cli)
target_compile_definitions(bl_cli_tests PRIVATE BL_CLI="$<TARGET_FILE:bricklayer-cli>"
                                                BL_CLI_TEST_OUT="${BL_EXPORT_OUT}/cli"
                                                BL_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                                                BL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
catch_discover_tests(bl_cli_tests TEST_PREFIX "cli: ")
