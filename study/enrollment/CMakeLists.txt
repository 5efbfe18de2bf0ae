target_sources(heritage_study PRIVATE allocation.cpp enrollment.cpp)
