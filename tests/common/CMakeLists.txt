heritage_add_test_suite(heritage_common_tests SOURCES result_test.cpp spsc_ring_test.cpp seqlock_test.cpp output_file_test.cpp LIBS heritage_common Threads::Threads)
