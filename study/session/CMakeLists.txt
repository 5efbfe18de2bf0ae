target_sources(heritage_study PRIVATE condition.cpp correction.cpp record_check.cpp session.cpp trial_metrics.cpp)
