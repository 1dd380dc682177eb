add_library(interlock_wheel wong_reece.cpp)
target_include_directories(interlock_wheel PUBLIC ${PROJECT_SOURCE_DIR})
