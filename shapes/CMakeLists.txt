add_library(interlock_shapes sphere.cpp ellipsoid.cpp sphere_union.cpp trisphere.cpp polyhedron.cpp shape.cpp hull2d.cpp stl.cpp)
target_include_directories(interlock_shapes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_shapes PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
