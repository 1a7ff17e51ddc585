# The numbered tutorials (docs/tutorials/): every NN_<topic>.cpp is one program film_tutorial_NN_<topic>.
# With tests on, each is also a ctest smoke test (label `unit`, so the normal pass runs it): it must
# run and exit 0, with its outputs written into the build folder.
file(GLOB _film_tutorials CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
list(SORT _film_tutorials)
foreach(_src IN LISTS _film_tutorials)
  get_filename_component(_stem ${_src} NAME_WE)
  set(_name film_tutorial_${_stem})
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE film::film film_dev_flags)
  film_link_optional(${_name})
  if(BUILD_TESTING AND FILM_BUILD_TESTS)
    add_test(NAME "tutorial: ${_stem}" COMMAND ${_name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties("tutorial: ${_stem}" PROPERTIES LABELS unit TIMEOUT 300)
  endif()
endforeach()
