add_library(interlock_contact mesh_io.cpp
  interaction/material.cpp interaction/hertz_mindlin.cpp interaction/linear_spring_dashpot.cpp
  interaction/rolling_epsd.cpp
  dispatch.cpp analytic.cpp backends.cpp sat.cpp sat_pruned.cpp overlap_reference.cpp mesh.cpp scenes.cpp polytope_point.cpp
  scorecard.cpp)
target_link_libraries(interlock_contact PUBLIC interlock_shapes PRIVATE PkgConfig::CCD fcl)
