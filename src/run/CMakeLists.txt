# A case run to its end with its frames, pictures, checkpoints and diagnostics (run).
target_sources(isph_run PRIVATE
  runner.cpp)
