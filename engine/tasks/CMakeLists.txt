target_sources(heritage_engine PRIVATE
  stencil.cpp
  embroidery_task.cpp
  glazing_task.cpp
)
