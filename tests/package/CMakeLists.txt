# The consumer project examples/consumer built two ways: against the install tree with
# find_package(film), and with add_subdirectory() of the source tree.
set(_film_prefix ${CMAKE_CURRENT_BINARY_DIR}/install)
add_test(NAME "package: cmake --install puts film into a prefix"
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_film_prefix})
set_tests_properties("package: cmake --install puts film into a prefix" PROPERTIES FIXTURES_SETUP film_installed
                     LABELS package)

add_test(NAME "package: a find_package(film) consumer builds against the install tree and runs"
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/examples/consumer
                 ${CMAKE_CURRENT_BINARY_DIR}/find_package
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${_film_prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 --test-command film_consumer)
set_tests_properties("package: a find_package(film) consumer builds against the install tree and runs"
                     PROPERTIES FIXTURES_REQUIRED film_installed PASS_REGULAR_EXPRESSION "film_consumer: ok"
                                LABELS package)

add_test(NAME "package: an add_subdirectory(film) consumer builds and runs"
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/examples/consumer
                 ${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DFILM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 --test-command film_consumer)
set_tests_properties("package: an add_subdirectory(film) consumer builds and runs"
                     PROPERTIES PASS_REGULAR_EXPRESSION "film_consumer: ok" LABELS package)
