add_library(interlock_studies scorecard.cpp table.cpp bench_settle.cpp cli/contact_json.cpp
            config/yaml_check.cpp config/soil_file.cpp
            config/bed_config.cpp bed_study.cpp config/wheel_config.cpp wheel_study.cpp)
target_compile_definitions(interlock_studies PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(interlock_studies PUBLIC interlock_contact interlock_integrate interlock_bed interlock_wheel yaml-cpp
                      PRIVATE nlohmann_json::nlohmann_json)

add_executable(interlock cli/main.cpp)
target_link_libraries(interlock PRIVATE interlock_studies CLI11::CLI11)

if(INTERLOCK_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
