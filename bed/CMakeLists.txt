add_library(interlock_bed scenes.cpp measure.cpp prepare.cpp presets.cpp bedfile.cpp picture.cpp triaxial.cpp)
target_link_libraries(interlock_bed PUBLIC interlock_integrate)
