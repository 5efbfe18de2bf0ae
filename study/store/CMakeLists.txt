# The SQL migrations are compiled into the binary, so a database can be
# created and upgraded without the source tree.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
heritage_embed_text(GLOB ${PROJECT_SOURCE_DIR}/data_schema/sqlite/*.sql DELIMITER heritage_sql
                    TEMPLATE migrations_embedded.cpp.in OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cpp
                    VARIABLE heritage_migration_entries)
find_package(OpenSSL REQUIRED)
heritage_study_module(store SOURCES
  database.cpp
  migrations.cpp
  audit.cpp
  study_store.cpp
  study_record.cpp
  protocol_snapshot.cpp
  participants.cpp
  allocation_slots.cpp
  sessions.cpp
  trials.cpp
  trial_metrics.cpp
  questionnaires.cpp
  recordings.cpp
  corrections.cpp
  effective_values.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cpp
  PUBLIC heritage_study_protocol SQLite::SQLite3
  PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)
