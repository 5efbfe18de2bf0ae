target_sources(heritage_study PRIVATE export.cpp sav.cpp telemetry_export.cpp trial_trace.cpp)
