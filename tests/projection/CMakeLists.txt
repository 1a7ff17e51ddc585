film_add_test(film_test_projection SOURCES test_projection.cpp alloc_counter.cpp)

# Peer: film_project against the PyTorch CPU implementation of FILM's mapping (skipped, exit 77,
# when torch is missing).
if(TARGET film_project AND FILM_PYTHON)
  add_test(NAME "projection peer: film_project agrees with the PyTorch FILM mapper within one cell"
           COMMAND ${FILM_PYTHON} ${PROJECT_SOURCE_DIR}/benchmarks/peers/projection_torch.py
                   --check --scenes 12 --film-project $<TARGET_FILE:film_project>)
  set_tests_properties("projection peer: film_project agrees with the PyTorch FILM mapper within one cell"
                       PROPERTIES LABELS peer SKIP_RETURN_CODE 77)
endif()
