# The time-stepping scheme (core).
target_sources(isph_core PRIVATE
  implicit_viscosity.cpp
  simulation.cpp)
