# Pictures and animations (render), the only library that links Cairo and giflib.
target_sources(isph_render PRIVATE
  gif.cpp
  picture.cpp)
