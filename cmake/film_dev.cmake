# Settings for film's own tests, examples and benchmarks. Nothing here is exported or global.

# Warnings live on this unexported target; film's own targets link it.
add_library(film_dev_flags INTERFACE)
target_compile_options(film_dev_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion -Wshadow>
  # clang checks Doxygen comments against the declarations (@param names); unknown commands are ours.
  $<$<CXX_COMPILER_ID:Clang>:-Wdocumentation -Wno-documentation-unknown-command>
  $<$<AND:$<BOOL:${FILM_WERROR}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)
if(FILM_SANITIZE)
  # GCC 12's sanitizer instrumentation makes -Wmaybe-uninitialized fire inside libstdc++'s <regex>
  # (used by xtensor's npy reader), a known false positive; the plain build keeps the warning.
  target_compile_options(film_dev_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined
                                                  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(film_dev_flags INTERFACE -fsanitize=address,undefined)
endif()

# Optional dependencies used by io/, tools and peers. Each is looked for once, here.
find_package(nlohmann_json 3 QUIET)
find_package(CLI11 QUIET CONFIG)
find_path(FILM_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
find_library(FILM_STB_LIBRARY stb)
if(FILM_STB_INCLUDE_DIR AND FILM_STB_LIBRARY AND NOT TARGET film_stb)
  add_library(film_stb INTERFACE)
  target_include_directories(film_stb SYSTEM INTERFACE ${FILM_STB_INCLUDE_DIR})
  target_link_libraries(film_stb INTERFACE ${FILM_STB_LIBRARY})
endif()

# Debian's Python owns the packages the peers need (scikit-fmm, torch); a python3 earlier on PATH may not.
find_program(FILM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FILM_PYTHON)
  find_program(FILM_PYTHON NAMES python3)
endif()

# film_add_tool(name SOURCES...): an executable of film's own (example, CLI tool) with the dev flags
# and every optional dependency that exists.
function(film_link_optional target)
  if(TARGET nlohmann_json::nlohmann_json)
    target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  if(TARGET CLI11::CLI11)
    target_link_libraries(${target} PRIVATE CLI11::CLI11)
  endif()
  if(TARGET film_stb)
    target_link_libraries(${target} PRIVATE film_stb)
  endif()
endfunction()

# Adds every immediate subdirectory of the current source directory that has a CMakeLists.txt,
# in sorted order (each component owns its folder; nobody edits a shared list).
function(film_add_subdirectories)
  file(GLOB _children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _children)
  foreach(_child IN LISTS _children)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_child}/CMakeLists.txt
       AND NOT _child IN_LIST ARGN)
      add_subdirectory(${_child})
    endif()
  endforeach()
endfunction()
