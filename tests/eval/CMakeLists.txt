film_add_test(film_test_eval SOURCES test_metrics.cpp test_error_modes.cpp test_report.cpp test_runner.cpp)

# ALFRED's own aggregation (a Python transcription of eval_task.get_metrics) against film_eval_report.
if(TARGET film_eval_report AND FILM_PYTHON)
  add_test(NAME film_eval_alfred_metrics_oracle
           COMMAND ${FILM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/alfred_metrics_oracle.py
                   $<TARGET_FILE:film_eval_report> ${CMAKE_CURRENT_BINARY_DIR}/alfred_metrics_oracle)
  set_tests_properties(film_eval_alfred_metrics_oracle PROPERTIES LABELS "peer;eval" SKIP_RETURN_CODE 77)
endif()

# The main example end to end: film_eval on four procedural episodes (two threads) must write a report
# of four episodes, episodes.jsonl and pictures. And the custom-agent example runs.
if(TARGET film_eval)
  add_test(NAME "film_eval: four procedural episodes write report.json, episodes.jsonl and pictures"
           COMMAND ${CMAKE_COMMAND} -DFILM_EVAL=$<TARGET_FILE:film_eval> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/film_eval_smoke
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/film_eval_smoke.cmake)
  set_tests_properties("film_eval: four procedural episodes write report.json, episodes.jsonl and pictures"
                       PROPERTIES LABELS "unit;tool")
endif()
if(TARGET custom_agent)
  add_test(NAME "custom_agent: the example composes an agent and runs two episodes" COMMAND custom_agent 2)
  set_tests_properties("custom_agent: the example composes an agent and runs two episodes"
                       PROPERTIES LABELS "unit;tool" PASS_REGULAR_EXPRESSION "episode 1 .*goal conditions")
endif()
