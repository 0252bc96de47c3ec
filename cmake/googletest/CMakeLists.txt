# GoogleTest built from Debian's sources for a cross target (see ../CrossDependencies.cmake).
if(NOT EXISTS /usr/src/googletest/CMakeLists.txt)
  message(FATAL_ERROR "/usr/src/googletest missing: run scripts/install-cross-deps.sh")
endif()
# Third-party code: keep the numeric flag, drop the project's -Werror warning set.
set_property(DIRECTORY PROPERTY COMPILE_OPTIONS -ffp-contract=off)
set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
add_subdirectory(/usr/src/googletest ${CMAKE_CURRENT_BINARY_DIR}/src EXCLUDE_FROM_ALL)
