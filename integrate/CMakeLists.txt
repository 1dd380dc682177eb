add_library(interlock_integrate world.cpp)
target_link_libraries(interlock_integrate PUBLIC interlock_contact OpenMP::OpenMP_CXX)
# The pair loop takes several square roots a contact. With errno semantics each std::sqrt is a
# sqrtsd plus a branch to a libm call for negative arguments (to set errno), which the compiler
# must keep: the call is not pure, so two sqrt(R delta) of one contact are not known equal, and
# registers are spilled around it. sqrt is correctly rounded either way, so this changes no result
# (the state hashes and the paper case's checkpoints are the same bytes); nothing here reads errno.
# (The rotation's sin and cos, whose sincos merging once moved bits, are no longer libm's for a
# DEM step's angles: integrate/rotation.hpp, sinCosSmall.)
target_compile_options(interlock_integrate PRIVATE -fno-math-errno)
