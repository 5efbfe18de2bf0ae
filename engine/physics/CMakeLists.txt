target_sources(heritage_engine PRIVATE
  vase_surface.cpp
  rigid_contact.cpp
  puncture.cpp
  fabric.cpp
  glaze_map.cpp
)
