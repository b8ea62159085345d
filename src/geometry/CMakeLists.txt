# Scenes of particles: boxes, wall chains, fills (geometry).
target_sources(isph_geometry PRIVATE
  box.cpp
  fill.cpp
  scenes.cpp
  wall_chain.cpp)
