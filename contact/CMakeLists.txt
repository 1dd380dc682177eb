add_library(interlock_contact mesh_io.cpp laws.cpp dispatch.cpp analytic.cpp backends.cpp sat.cpp mesh.cpp scenes.cpp polytope_point.cpp)
target_link_libraries(interlock_contact PUBLIC interlock_shapes PRIVATE PkgConfig::CCD fcl)
