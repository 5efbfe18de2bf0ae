# Analysis benchmarks (issue 3): accuracy against time on NIST SmLs09, a
# 1e6-row 2x2 Type III ANOVA from a generated CSV end to end, and the cost of
# exact-decimal parsing against std::from_chars, and the general factorial
# (between x within) ANOVA on obk.long-shaped designs of 16 to 4,800 subjects.
heritage_add_benchmark(heritage_bench_anova_accuracy SOURCES nist_accuracy_bench.cpp LIBS heritage_analysis)
heritage_add_benchmark(heritage_bench_anova_million SOURCES anova_million_bench.cpp LIBS heritage_analysis)
heritage_add_benchmark(heritage_bench_decimal_parse SOURCES decimal_parse_bench.cpp LIBS heritage_analysis)
heritage_add_benchmark(heritage_bench_anova_factorial SOURCES factorial_bench.cpp LIBS heritage_analysis)
# Linear mixed models against lme4/lmerTest/pbkrtest (issue 16).
if(TARGET heritage_models)
  heritage_add_benchmark(heritage_bench_lmm SOURCES lmm_bench.cpp LIBS heritage_models)
endif()
# Ordinal models and the aligned rank transform against ordinal / base R (issue 16).
if(TARGET heritage_models)
  heritage_add_benchmark(heritage_bench_ordinal_art SOURCES ordinal_art_bench.cpp LIBS heritage_models)
endif()
# Binomial GLMMs against lme4::glmer (issue 16 item 2).
if(TARGET heritage_models)
  heritage_add_benchmark(heritage_bench_glmm SOURCES glmm_bench.cpp LIBS heritage_models)
endif()
