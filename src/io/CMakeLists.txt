# Files in and out (io): parameters, checkpoints, VTK, atomic and appended files.
target_sources(isph_io PRIVATE
  append_file.cpp
  atomic_file.cpp
  checkpoint.cpp
  parameters.cpp
  run_lock.cpp
  same_settings.cpp
  setting.cpp
  vtk.cpp)
