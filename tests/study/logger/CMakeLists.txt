heritage_add_test_suite(heritage_telemetry_format_tests SOURCES telemetry_format_test.cpp LIBS heritage_study)
# Counts heap allocations (replaces operator new), so it gets its own binary.
heritage_add_test_suite(heritage_telemetry_push_allocation_tests SOURCES telemetry_push_allocation_test.cpp LIBS heritage_study)
# The replacement operator new/delete pair malloc/free consistently; GCC 12
# at -O1 still flags free() on operator new's result (-Wmismatched-new-delete).
target_compile_options(heritage_telemetry_push_allocation_tests PRIVATE -Wno-mismatched-new-delete)
