add_library(bl_session STATIC session.cpp export_job.cpp)
target_link_libraries(bl_session PUBLIC bl_core bl_io)
