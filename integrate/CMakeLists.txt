add_library(interlock_integrate world.cpp)
target_link_libraries(interlock_integrate PUBLIC interlock_contact OpenMP::OpenMP_CXX)
# The pair loop takes several square roots a contact. With errno semantics each std::sqrt is a
# sqrtsd plus a branch to a libm call for negative arguments (to set errno), which the compiler
# must keep: it cannot merge two sqrt(R delta) of one contact, and spills registers for the call.
# sqrt is correctly rounded either way, so this changes no result; nothing here reads errno.
target_compile_options(interlock_integrate PRIVATE -fno-math-errno)
