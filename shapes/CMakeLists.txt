# util/: the project's lowest-level helpers (binary I/O, seeded RNG, atomic file writes, clocks,
# resource use), used from shapes/ upward; depends on Eigen only (binio writes Vec3/Quat).
add_library(interlock_util util/files.cpp util/clock.cpp util/resources.cpp)
target_include_directories(interlock_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_util PUBLIC Eigen3::Eigen)

add_library(interlock_shapes sphere.cpp ellipsoid.cpp sphere_union.cpp trisphere.cpp polyhedron.cpp shape.cpp grain.cpp hull2d.cpp
            stl.cpp)
target_include_directories(interlock_shapes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_shapes PUBLIC interlock_util Eigen3::Eigen PRIVATE CGAL::CGAL)
