target_sources(heritage_study PRIVATE export.cpp sav.cpp)
