target_sources(heritage_study PRIVATE condition.cpp correction.cpp session.cpp)
