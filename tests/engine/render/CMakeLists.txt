heritage_add_test_suite(heritage_render_tests
  SOURCES
    brdf_reference_test.cpp
    ggx_integrals_test.cpp
    shader_variant_test.cpp
    gpu_vs_cpu_test.cpp
    stereo_test.cpp
    eye_draw_test.cpp
    render_scene_test.cpp
    anisotropy_test.cpp
    cli_render_test.cpp
    timing_test.cpp
    live_update_test.cpp
    ../../support/no_leak_check.cpp
  LIBS heritage_render)
# Counts heap allocations (replaces operator new), so it gets its own binary.
heritage_add_test_suite(heritage_render_alloc_tests SOURCES live_update_allocation_test.cpp ../../support/no_leak_check.cpp LIBS heritage_render)
# The replacement operator new/delete pair malloc/free consistently; GCC 12
# at -O1 still flags free() on operator new's result (-Wmismatched-new-delete).
set_source_files_properties(live_update_allocation_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)
