# The study layer: one static library per module, each with the modules it
# really uses (PUBLIC where one of its public headers includes the other
# module, PRIVATE where only its sources do). The module dependency table in
# tests/layering/check_layering.sh is the same graph; ctest (layering.check)
# fails on an include that the table does not allow, and on an include of
# another module's detail/ header (a module's internals).
#
#   questionnaire  <- protocol <- store <- enrollment <- session <- export
#                                  store <- logger;  session, logger <- participants
#                                  store, analysis <- dataset
#                                         analysis <- benchreport
#             participants, dataset <- power
#
# heritage_study is the whole layer, for the programs (CLI, app, tests,
# benchmarks, fuzz targets) that use all of it.
function(heritage_study_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(heritage_study_${name} STATIC ${ARG_SOURCES})
  target_include_directories(heritage_study_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(heritage_study_${name} PUBLIC heritage_common ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

foreach(sub questionnaire protocol store enrollment session export logger participants)
  add_subdirectory(${sub})
endforeach()

add_library(heritage_study INTERFACE)
target_link_libraries(heritage_study INTERFACE
  heritage_study_questionnaire heritage_study_protocol heritage_study_store heritage_study_enrollment
  heritage_study_session heritage_study_export heritage_study_logger heritage_study_participants)

# study/dataset builds the analysis module's neutral Dataset from a study
# database: the study layer's one edge into analysis.
# study/power (simulation-based power) analyses simulated studies: it needs both.
if(HERITAGE_WITH_ANALYSIS)
  add_subdirectory(dataset)
  add_subdirectory(benchreport)  # the accuracy-against-time report (`heritage bench report`)
  add_subdirectory(power)
endif()
