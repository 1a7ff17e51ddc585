film_add_test(film_test_planning SOURCES test_planning.cpp test_fast_paths.cpp ../projection/alloc_counter.cpp)
film_add_test(film_test_planning_slow SOURCES test_floor_plans.cpp LABELS slow)
