# The layering rules (tests/layering/check_layering.sh says which) as one ctest.
add_test(NAME layering.check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${PROJECT_SOURCE_DIR})
