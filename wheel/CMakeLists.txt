add_library(interlock_wheel wong_reece.cpp geometry.cpp rig.cpp series_stats.cpp)
target_include_directories(interlock_wheel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_wheel PUBLIC interlock_bed)
