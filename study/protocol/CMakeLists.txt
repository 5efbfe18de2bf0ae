target_sources(heritage_study PRIVATE loader.cpp scene_overrides.cpp)
