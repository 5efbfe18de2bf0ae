target_sources(heritage_study PRIVATE telemetry.cpp logger.cpp)
