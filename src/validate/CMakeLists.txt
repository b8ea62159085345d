# isph validate: the validation cases against their references (studies).
target_sources(isph_studies PRIVATE
  arrival.cpp
  belt.cpp
  case_common.cpp
  cases.cpp
  cavity.cpp
  channel.cpp
  contour_front.cpp
  dam_break.cpp
  frames.cpp
  hydrostatic.cpp
  melt_channel.cpp
  power_law_couette.cpp
  probes.cpp
  released_column.cpp
  spin_up.cpp
  taylor_couette.cpp
  taylor_green.cpp
  validate.cpp)
# validate.cpp reads its published reference tables from data/reference and draws its
# plots with tools/plot_validation.py (both overridable at run time, see validate.hpp).
set_source_files_properties(validate.cpp TARGET_DIRECTORY isph_studies PROPERTIES COMPILE_DEFINITIONS
  "ISPH_REFDATA_DIR=\"${PROJECT_SOURCE_DIR}/data/reference\";ISPH_PLOT_SCRIPT=\"${PROJECT_SOURCE_DIR}/tools/plot_validation.py\"")
