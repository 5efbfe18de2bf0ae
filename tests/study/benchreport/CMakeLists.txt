# The accuracy-against-time report: its writer on canned Google Benchmark
# JSON, and `heritage bench report` on stand-in benchmark programs.
heritage_add_test_suite(heritage_benchreport_tests SOURCES report_test.cpp bench_report_cli_test.cpp
  LIBS heritage_study_benchreport)
