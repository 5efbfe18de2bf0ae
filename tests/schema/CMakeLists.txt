# Shipped protocols and scenes against their JSON Schemas, with Debian's
# python3-jsonschema (not a pyenv python that lacks it).
add_test(NAME schema.shipped_files_validate
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_schemas.py ${PROJECT_SOURCE_DIR})
