target_sources(heritage_engine PRIVATE
  scene_loader.cpp
  scene_validation.cpp
)
