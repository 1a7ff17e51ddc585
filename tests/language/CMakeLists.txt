film_add_test(film_test_language SOURCES test_templates.cpp test_parser.cpp)
film_add_test(film_test_language_film SOURCES test_film_predictions.cpp)
# Reads every trajectory of FILM_ALFRED_DATA/json_2.1.0 (34 MB of JSON): slow under the sanitizers.
film_add_test(film_test_language_slow SOURCES test_expert_plans.cpp LABELS slow)

# The CLI tools on a sentence (needs the examples).
if(TARGET film_parse)
  add_test(NAME film_parse_cli_smoke
           COMMAND sh -c "echo 'Put a chilled apple on the counter.' | \"$<TARGET_FILE:film_parse>\" | grep -q '\"task_type\":\"pick_cool_then_place_in_recep\",\"object_target\":\"Apple\"'")
  set_tests_properties(film_parse_cli_smoke PROPERTIES LABELS "unit;tool")
  # --jsonl: the goal names no receptacle, the steps do.
  add_test(NAME film_parse_cli_steps_smoke
           COMMAND sh -c "echo '{\"goal\": \"Put the apple away.\", \"steps\": [\"pick up the apple\", \"put the apple on the counter\"]}' | \"$<TARGET_FILE:film_parse>\" --jsonl | grep -q '\"object_target\":\"Apple\",\"parent_target\":\"CounterTop\"'")
  set_tests_properties(film_parse_cli_steps_smoke PROPERTIES LABELS "unit;tool")
  # --n-best 3: the best parse first (as without the flag), then two alternatives; 0 is refused.
  add_test(NAME film_parse_cli_n_best
           COMMAND sh -c "out=$(echo 'Put a chilled apple on the counter.' | \"$<TARGET_FILE:film_parse>\" --n-best 3) && echo \"$out\" | grep -q '^{\"task_type\":\"pick_cool_then_place_in_recep\",\"object_target\":\"Apple\"' && test $(echo \"$out\" | grep -o '\"task_type\"' | wc -l) -eq 3 && ! \"$<TARGET_FILE:film_parse>\" --n-best 0 </dev/null 2>/dev/null")
  set_tests_properties(film_parse_cli_n_best PROPERTIES LABELS "unit;tool")
endif()
