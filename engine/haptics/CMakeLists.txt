target_sources(heritage_engine PRIVATE
  device_limits.cpp
)
