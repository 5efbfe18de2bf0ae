# The SQL migrations are compiled into the binary, so a database can be
# created and upgraded without the source tree.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
heritage_embed_text(GLOB ${PROJECT_SOURCE_DIR}/data_schema/sqlite/*.sql DELIMITER heritage_sql
                    TEMPLATE migrations_embedded.cpp.in OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cpp
                    VARIABLE heritage_migration_entries)
# The git commit the build comes from, for the provenance of every output.
set(HERITAGE_GIT_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE heritage_git_head OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE heritage_git_rc ERROR_QUIET)
  if(heritage_git_rc EQUAL 0 AND heritage_git_head MATCHES "^[0-9a-f]+$")
    set(HERITAGE_GIT_COMMIT ${heritage_git_head})
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE heritage_git_changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT heritage_git_changes STREQUAL "")
      string(APPEND HERITAGE_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()
configure_file(build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp @ONLY)
find_package(OpenSSL REQUIRED)
heritage_study_module(store SOURCES
  database.cpp
  row_chain.cpp
  provenance.cpp
  session_environment.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp
  migrations.cpp
  audit.cpp
  study_store.cpp
  study_record.cpp
  protocol_snapshot.cpp
  trial_quality.cpp
  participants.cpp
  allocation_slots.cpp
  sessions.cpp
  trials.cpp
  trial_metrics.cpp
  questionnaires.cpp
  recordings.cpp
  sha256_stream.cpp
  corrections.cpp
  effective_values.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cpp
  PUBLIC heritage_study_protocol SQLite::SQLite3
  PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)
