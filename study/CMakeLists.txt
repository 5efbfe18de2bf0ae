# heritage_study: protocol loading, the SQLite store, enrollment, sessions,
# questionnaires, simulated participants and exports.
add_library(heritage_study STATIC)
target_include_directories(heritage_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_study
  PUBLIC heritage_common heritage_engine nlohmann_json::nlohmann_json SQLite::SQLite3 Threads::Threads
  PRIVATE heritage_readstat)
foreach(sub store protocol enrollment session questionnaire export logger participants)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# study/dataset builds the analysis module's neutral Dataset from a study
# database: its own target, since it is the study layer's one edge into analysis.
if(HERITAGE_WITH_ANALYSIS)
  add_subdirectory(dataset)
endif()
