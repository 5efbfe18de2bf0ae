add_library(heritage_common STATIC
  error.cpp
  log.cpp
  json_reader.cpp
  clock.cpp
  output_file.cpp
)
target_include_directories(heritage_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_common PUBLIC heritage_warnings nlohmann_json::nlohmann_json)
