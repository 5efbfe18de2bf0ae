heritage_add_test_suite(heritage_engine_tasks_tests
  SOURCES embroidery_task_test.cpp glazing_task_test.cpp step_test.cpp
  LIBS heritage_engine)
# Counts heap allocations (replaces operator new), so it gets its own binary.
heritage_add_test_suite(heritage_engine_alloc_tests SOURCES step_allocation_test.cpp LIBS heritage_engine)
# The replacement operator new/delete pair malloc/free consistently; GCC 12
# at -O1 still flags free() on operator new's result (-Wmismatched-new-delete).
set_source_files_properties(step_allocation_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)
