film_add_test(film_test_fmm SOURCES test_fast_marching.cpp test_no_alloc.cpp test_queue.cpp)

# scikit-fmm as the oracle of film_fmm on synthetic grids and every ALFRED floor plan (exit 77 = skipped
# when python3-scikit-fmm is missing; the floor plans need FILM_ALFRED_DATA).
if(TARGET film_fmm AND FILM_PYTHON)
  add_test(NAME film_fmm_skfmm_oracle
           COMMAND ${FILM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/skfmm_oracle.py --film-fmm $<TARGET_FILE:film_fmm>)
  set_tests_properties(film_fmm_skfmm_oracle PROPERTIES LABELS peer SKIP_RETURN_CODE 77)
endif()

# --query-level without --query is a usage error (exit != 0, CLI11 names the missing option).
if(TARGET film_fmm)
  add_test(NAME "film_fmm: --query-level needs --query"
           COMMAND film_fmm --mask none.npy --sources none.npy --query-level)
  set_tests_properties("film_fmm: --query-level needs --query"
                       PROPERTIES LABELS "unit;tool" PASS_REGULAR_EXPRESSION "--query-level requires --query")
endif()

# The FMM problems of the agent's own planning decisions (film_record_fmm on procedural episodes),
# checked against scikit-fmm: every value the exact heap freezes at the agent's level and the agent's
# reachability (exit 77 = skipped when python3-scikit-fmm is missing).
if(TARGET film_record_fmm AND TARGET film_fmm AND FILM_PYTHON)
  set(_film_recorded ${CMAKE_CURRENT_BINARY_DIR}/recorded_fmm_problems)
  add_test(NAME film_record_fmm_procedural
           COMMAND film_record_fmm --out ${_film_recorded} --episodes 4 --every 7 --quiet)
  set_tests_properties(film_record_fmm_procedural PROPERTIES LABELS "tool" FIXTURES_SETUP film_recorded_fmm
                       PASS_REGULAR_EXPRESSION "film_record_fmm: [1-9][0-9]* problems from 4 episodes")
  add_test(NAME film_fmm_recorded_problems
           COMMAND ${FILM_PYTHON} ${PROJECT_SOURCE_DIR}/benchmarks/peers/fmm_decisions.py --problems ${_film_recorded}
                   --film-fmm $<TARGET_FILE:film_fmm> --check-only)
  set_tests_properties(film_fmm_recorded_problems PROPERTIES LABELS peer SKIP_RETURN_CODE 77
                       FIXTURES_REQUIRED film_recorded_fmm)
endif()
