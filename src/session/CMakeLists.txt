add_library(bl_session STATIC session.cpp export_job.cpp)
target_link_libraries(bl_session PUBLIC bl_core bl_io)
if(EMSCRIPTEN)
  # Session::load catches a reader that runs out of memory (only files compiled with -fexceptions
  # can catch; see cmake/ThirdParty.cmake).
  set_source_files_properties(session.cpp PROPERTIES COMPILE_OPTIONS -fexceptions)
endif()
