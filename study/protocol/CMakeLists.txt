target_sources(heritage_study PRIVATE loader.cpp)
