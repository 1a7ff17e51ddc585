# Every examples/*.cpp is one program named after its file (01_core_tour.cpp -> film_example_01_core_tour,
# film_fmm.cpp -> film_fmm); folders with their own CMakeLists.txt are added too (consumer/ is a
# standalone project and is built by tests/package instead).
# FILM_TOOLS limits which of them are built (the tutorials are always built): scripts/test's sanitizer
# pass builds only the tools its tests run.
set(FILM_TOOLS "all" CACHE STRING
    "examples/*.cpp programs to build, by target name (a ;-list), or `all`; the tutorials are always built")
file(GLOB _film_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(SORT _film_examples)
set(_film_known_tools)
foreach(_src IN LISTS _film_examples)
  get_filename_component(_stem ${_src} NAME_WE)
  if(_stem MATCHES "^[0-9]")
    set(_name film_example_${_stem})
  else()
    set(_name ${_stem})
  endif()
  list(APPEND _film_known_tools ${_name})
  if(NOT FILM_TOOLS STREQUAL "all" AND NOT _name IN_LIST FILM_TOOLS)
    continue()
  endif()
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE film::film film_dev_flags)
  film_link_optional(${_name})
endforeach()
if(NOT FILM_TOOLS STREQUAL "all")
  foreach(_name IN LISTS FILM_TOOLS)
    if(NOT _name IN_LIST _film_known_tools)
      message(FATAL_ERROR "FILM_TOOLS: no program named '${_name}' in examples/ (known: ${_film_known_tools})")
    endif()
  endforeach()
endif()
film_add_subdirectories(consumer)
