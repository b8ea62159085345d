# A project outside isph, built against an installed isph by tests/install/test_install.cmake:
# find_package(isph) and the case layer, which draws nothing.
cmake_minimum_required(VERSION 3.20)
project(isph_consumer LANGUAGES CXX)

find_package(isph 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE isph::io)

# The targets a target links, all the way down ($<LINK_ONLY:...> included).
function(link_closure target out)
  set(seen)
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(deps ${t} INTERFACE_LINK_LIBRARIES)
    foreach(d IN LISTS deps)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
      list(APPEND todo ${d})
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# The core and the case layer link no drawing and no command line.
foreach(lib isph::core isph::io)
  link_closure(${lib} closure)
  foreach(banned isph::render PkgConfig::CAIRO GIF::GIF CLI11::CLI11)
    if(banned IN_LIST closure)
      message(FATAL_ERROR "${lib} links ${banned}: ${closure}")
    endif()
  endforeach()
endforeach()
# And each installed library is there to link.
foreach(lib core geometry io render run studies isph)
  if(NOT TARGET isph::${lib})
    message(FATAL_ERROR "the package has no isph::${lib}")
  endif()
endforeach()
