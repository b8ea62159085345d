# Wall and body motion laws (core).
target_sources(isph_core PRIVATE
  motion.cpp)
