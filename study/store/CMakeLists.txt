# The SQL migrations are compiled into the binary, so a database can be
# created and upgraded without the source tree.
file(GLOB heritage_migrations CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data_schema/sqlite/*.sql)
list(SORT heritage_migrations)
set(heritage_migration_entries "")
foreach(f ${heritage_migrations})
  get_filename_component(fname ${f} NAME)
  file(READ ${f} sql)
  string(APPEND heritage_migration_entries "  {\"${fname}\", R\"heritage_sql(${sql})heritage_sql\"},\n")
endforeach()
configure_file(migrations_embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${heritage_migrations})
target_sources(heritage_study PRIVATE
  database.cpp
  migrations.cpp
  audit.cpp
  study_store.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/migrations_embedded.cpp
)
find_package(OpenSSL REQUIRED)
target_link_libraries(heritage_study PRIVATE OpenSSL::Crypto)
