# Scenes of particles: boxes, wall chains, fills (geometry).
target_sources(isph_geometry PRIVATE
  box.cpp
  extrude.cpp
  fill.cpp
  scenes.cpp
  screw_channel.cpp
  wall_chain.cpp)
