heritage_add_test_suite(heritage_analysis_tests
  SOURCES
    decimal_test.cpp
    csv_dataset_test.cpp
    nist_test.cpp
    twoway_test.cpp
    mixed_test.cpp
    factorial_test.cpp
    afex_compare.cpp
    hard_cases_test.cpp
    descriptives_test.cpp
    power_test.cpp
    consistency_test.cpp
    report_test.cpp
    cli_test.cpp
    r_crosscheck_test.cpp
    rank_tests_test.cpp
  LIBS heritage_analysis)
