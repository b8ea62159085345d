# The linear solvers (core); hypre and MPI are private to amg.cpp.
target_sources(isph_core PRIVATE
  amg.cpp
  bicgstab.cpp
  cg.cpp
  solver.cpp)
