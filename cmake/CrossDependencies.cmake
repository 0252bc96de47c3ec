# Dependencies of a cross build. Debian's -dev packages install host (x86-64) libraries, so:
#  - header-only nlohmann-json and CLI11 are used from the host's headers, but through
#    include directories that hold nothing else (putting /usr/include itself on a cross compiler's
#    path would shadow the target's libc headers with the host's);
#  - GoogleTest is built from the sources Debian's googletest package ships in /usr/src/googletest.
set(TRAJMICRO_HOST_HEADERS ${CMAKE_BINARY_DIR}/host-headers)
file(MAKE_DIRECTORY ${TRAJMICRO_HOST_HEADERS})
foreach(dir nlohmann CLI)
  if(NOT EXISTS /usr/include/${dir})
    message(FATAL_ERROR "/usr/include/${dir} missing: run scripts/install-deps.sh")
  endif()
  file(CREATE_LINK /usr/include/${dir} ${TRAJMICRO_HOST_HEADERS}/${dir} SYMBOLIC)
endforeach()

add_library(trajmicro_cross_json INTERFACE)
target_include_directories(trajmicro_cross_json SYSTEM INTERFACE ${TRAJMICRO_HOST_HEADERS})
add_library(nlohmann_json::nlohmann_json ALIAS trajmicro_cross_json)
add_library(trajmicro_cross_cli11 INTERFACE)
target_include_directories(trajmicro_cross_cli11 SYSTEM INTERFACE ${TRAJMICRO_HOST_HEADERS})
add_library(CLI11::CLI11 ALIAS trajmicro_cross_cli11)

# GoogleTest from source, in a directory scope of its own (cmake/googletest) so that the
# project's warning flags do not apply to third-party code.
macro(trajmicro_add_googletest_from_source)
  add_subdirectory(${PROJECT_SOURCE_DIR}/cmake/googletest ${CMAKE_BINARY_DIR}/googletest)
endmacro()
