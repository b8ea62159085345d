# The neighbour search (core).
target_sources(isph_core PRIVATE
  cell_list.cpp)
