# All third-party dependencies, found once. The Debian package for each is in
# packages.txt at the repository root (the one list run.sh installs from).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Boost 1.74 REQUIRED)            # Boost.Math is header-only
find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PNG REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
if(HERITAGE_WITH_ANALYSIS)
  # The mixed models (analysis/models): Eigen's dense and sparse Cholesky
  # (libeigen3-dev) and NLopt's BOBYQA (libnlopt-dev), the optimizer lme4 uses.
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
endif()
if(HERITAGE_WITH_RENDER)
  include(${CMAKE_CURRENT_LIST_DIR}/ImGui.cmake)  # the session app's UI
  # The session app's headset display: Debian's OpenXR loader (libopenxr-dev)
  # and Xlib for its GLX graphics binding.
  pkg_check_modules(OPENXR REQUIRED IMPORTED_TARGET openxr)
  find_package(X11 REQUIRED)
endif()
# Debian's libreadstat-dev ships no pkg-config or CMake file.
find_path(READSTAT_INCLUDE_DIR readstat.h REQUIRED)
find_library(READSTAT_LIBRARY readstat REQUIRED)
add_library(heritage_readstat INTERFACE)
target_include_directories(heritage_readstat INTERFACE ${READSTAT_INCLUDE_DIR})
target_link_libraries(heritage_readstat INTERFACE ${READSTAT_LIBRARY})
if(HERITAGE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HERITAGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
