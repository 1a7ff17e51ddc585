cmake_minimum_required(VERSION 3.21)

# The version has one source: include/film/version.hpp.
file(STRINGS include/film/version.hpp _film_version_lines REGEX "^#define FILM_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _film_version_lines)
  string(REGEX MATCH "FILM_VERSION_([A-Z]+) ([0-9]+)" _match "${_line}")
  set(FILM_VERSION_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(film VERSION ${FILM_VERSION_MAJOR}.${FILM_VERSION_MINOR}.${FILM_VERSION_PATCH}
        DESCRIPTION "FILM (Min et al., ICLR 2022) as a header-only C++20 library"
        LANGUAGES CXX)

include(CTest)  # owns BUILD_TESTING
include(GNUInstallDirs)

option(FILM_BUILD_TESTS "Build film's tests" ${PROJECT_IS_TOP_LEVEL})
option(FILM_BUILD_EXAMPLES "Build film's examples and tools" ${PROJECT_IS_TOP_LEVEL})
option(FILM_BUILD_BENCHMARKS "Build film's benchmarks (use a Release build)" ${PROJECT_IS_TOP_LEVEL})
option(FILM_INSTALL "Generate film's install rules" ${PROJECT_IS_TOP_LEVEL})
option(FILM_WERROR "Treat warnings as errors in film's own tests, examples and benchmarks" OFF)
option(FILM_SANITIZE "Build film's own targets with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FILM_HEADER_CHECK "Compile every public header on its own (one TU per header)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(xtensor 0.24 REQUIRED)

add_library(film INTERFACE)
add_library(film::film ALIAS film)
target_compile_features(film INTERFACE cxx_std_20)
target_include_directories(film INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(film INTERFACE Eigen3::Eigen xtensor)

# Opt-in: -march=native for users who want it (never applied by default).
add_library(film_native INTERFACE)
add_library(film::native ALIAS film_native)
target_compile_options(film_native INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)

if(PROJECT_IS_TOP_LEVEL)
  include(cmake/film_dev.cmake)
endif()

if(FILM_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS film film_native EXPORT filmTargets)
  install(DIRECTORY include/film DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(_film_cmake_dir ${CMAKE_INSTALL_DATADIR}/cmake/film)
  install(EXPORT filmTargets NAMESPACE film:: DESTINATION ${_film_cmake_dir})
  configure_package_config_file(cmake/filmConfig.cmake.in ${PROJECT_BINARY_DIR}/filmConfig.cmake
                                INSTALL_DESTINATION ${_film_cmake_dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/filmConfigVersion.cmake
                                   COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/filmConfig.cmake ${PROJECT_BINARY_DIR}/filmConfigVersion.cmake
          DESTINATION ${_film_cmake_dir})
  install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

# examples/ before tests/: tests that run a tool test `if(TARGET <tool>)`.
if(FILM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BUILD_TESTING AND FILM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FILM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
