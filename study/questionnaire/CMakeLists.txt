target_sources(heritage_study PRIVATE nasa_tlx.cpp tlx_presentation.cpp)
