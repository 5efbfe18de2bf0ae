heritage_add_test_suite(heritage_engine_tasks_tests
  SOURCES embroidery_task_test.cpp glazing_task_test.cpp step_test.cpp
  LIBS heritage_engine)
# Counts heap allocations (replaces operator new), so it gets its own binary.
heritage_add_test_suite(heritage_engine_alloc_tests SOURCES step_allocation_test.cpp LIBS heritage_engine)
