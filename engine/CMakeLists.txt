# heritage_engine: scenes, model/state/step, physics, tasks and the haptic
# device layer. No GL here (that is heritage_render, in engine/render/).
# Each subfolder adds its sources with target_sources() in its own CMakeLists.txt.
add_library(heritage_engine STATIC)
target_include_directories(heritage_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_engine
  PUBLIC heritage_common nlohmann_json::nlohmann_json glm::glm Threads::Threads
  PRIVATE PkgConfig::LIBUSB ${CMAKE_DL_LIBS})
target_sources(heritage_engine PRIVATE
  event.cpp
  model.cpp
  state.cpp
  step.cpp
  snapshot.cpp
)
foreach(sub haptics scene physics tasks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
