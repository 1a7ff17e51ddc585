find_package(Catch2 REQUIRED)
include(Catch)

# Catch2's main, compiled once for all test executables (v3: Catch2WithMain).
if(TARGET Catch2::Catch2WithMain)
  add_library(film_test_main INTERFACE)
  target_link_libraries(film_test_main INTERFACE Catch2::Catch2WithMain)
else()
  add_library(film_test_main STATIC support/main.cpp)
  target_link_libraries(film_test_main PUBLIC Catch2::Catch2 film::film)
  target_compile_features(film_test_main PUBLIC cxx_std_20)
endif()
target_include_directories(film_test_main INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Precompiled header for every film_add_test executable: Catch2, nlohmann_json and the standard
# library, which make up most of the ~100k-150k preprocessed lines of each test TU, are parsed once
# (per build tree) instead of once per TU. film's own headers stay out of it, so each test still has
# to include what it uses. FILM_TEST_PCH=OFF builds without it.
option(FILM_TEST_PCH "Precompile Catch2, nlohmann_json and standard headers for the tests" ON)
if(FILM_TEST_PCH)
  add_library(film_test_pch OBJECT support/pch.cpp)
  target_link_libraries(film_test_pch PRIVATE film::film film_test_main film_dev_flags)
  film_link_optional(film_test_pch)
  set(_film_pch_headers "${CMAKE_CURRENT_SOURCE_DIR}/support/film_catch.hpp"
      <algorithm> <array> <cmath> <cstddef> <cstdint> <filesystem> <fstream> <functional> <limits>
      <map> <memory> <numeric> <optional> <random> <set> <span> <sstream> <string> <string_view>
      <unordered_map> <utility> <vector>)
  if(TARGET nlohmann_json::nlohmann_json)
    list(APPEND _film_pch_headers <nlohmann/json.hpp>)
  endif()
  target_precompile_headers(film_test_pch PRIVATE ${_film_pch_headers})
endif()

# film_add_test(<name> SOURCES <files...> [LIBRARIES <targets...>] [LABELS <labels...>])
#   One Catch2 executable per component (film_test_<component>); each TEST_CASE becomes a ctest test
#   labelled `unit`, or LABELS (e.g. `slow`) when given. Label `slow` for cases that take more than a few seconds: the
#   sanitizer pass of scripts/test skips `slow`, `peer` and `package`, and with FILM_SLOW_TESTS=OFF
#   (that pass) the `slow` executables are not even built.
#   Tests read FILM_DATA / FILM_ALFRED_DATA from the environment (scripts/test sets them).
#   TEST_CASE names must not contain square brackets or semicolons (CMake list syntax).
option(FILM_SLOW_TESTS "Build the test executables labelled `slow` (whole-split data tests)" ON)
function(film_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  if(NOT FILM_SLOW_TESTS AND "slow" IN_LIST ARG_LABELS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE film::film film_test_main film_dev_flags ${ARG_LIBRARIES})
  film_link_optional(${name})
  if(FILM_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM film_test_pch)
  endif()
  # One label per executable (a list would be split by catch_discover_tests' PROPERTIES): LABELS' first
  # entry, else `unit`.
  set(_label unit)
  if(ARG_LABELS)
    list(GET ARG_LABELS 0 _label)
  endif()
  # `slow` cases start first under ctest -j (a clean build has no timing history to order them by),
  # so the longest ones do not run last, alone, on one core.
  set(_cost 0)
  if(_label STREQUAL "slow")
    set(_cost 100)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS ${_label} COST ${_cost})
endfunction()

film_add_subdirectories()
