# The case layer (io): the case schema, reading a case file, building its scene.
# The built-in cases are embedded by src/CMakeLists.txt (cmake/embed_cases.cmake).
target_sources(isph_io PRIVATE
  case.cpp)
