target_sources(heritage_study PRIVATE condition.cpp session.cpp)
