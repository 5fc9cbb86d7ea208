# CMakeLists.txt - the vvs core for a CMake project, firmware included:
#
#   set(VVS_REAL float)                  # or double (the default)
#   add_subdirectory(vvs)
#   target_link_libraries(app PRIVATE vvs::core)
#
# With a cross toolchain file (CMAKE_TOOLCHAIN_FILE) the core builds for the
# target like any other library of the project: tests/install/firmware does
# it for a Cortex-M4F.  The sources are vvs.mk's (every src/*.c).  Only the
# core: programs on a host use the installed package (`make install`, then
# find_package(vvs) gives vvs::core, vvs::host, vvs::ports; README).
cmake_minimum_required(VERSION 3.13)

# the version is include/vvs.h's
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/vvs.h _vvs_version
     REGEX "^#define VVS_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
string(REGEX REPLACE "#define VVS_VERSION_[A-Z]+ " "" _vvs_version "${_vvs_version}")
string(REPLACE ";" "." _vvs_version "${_vvs_version}")
project(vvs VERSION ${_vvs_version} LANGUAGES C)

# a parent project's set(VVS_REAL float) wins over the cache (CMake < 3.21
# would drop it when the cache entry is made)
if(NOT DEFINED VVS_REAL)
  set(VVS_REAL double CACHE STRING "precision of vvs_real: double or float")
  set_property(CACHE VVS_REAL PROPERTY STRINGS double float)
endif()
if(NOT VVS_REAL MATCHES "^(double|float)$")
  message(FATAL_ERROR "VVS_REAL must be float or double (is ${VVS_REAL})")
endif()

file(GLOB VVS_CORE_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(vvs_core STATIC ${VVS_CORE_SRC})
add_library(vvs::core ALIAS vvs_core)
set_target_properties(vvs_core PROPERTIES OUTPUT_NAME vvs C_STANDARD 99 C_STANDARD_REQUIRED ON
                                          C_EXTENSIONS OFF)
target_include_directories(vvs_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
if(VVS_REAL STREQUAL "float")
  target_compile_definitions(vvs_core PUBLIC VVS_USE_FLOAT)
endif()
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # the core never reads errno: sqrt is one instruction, no libm fallback
  target_compile_options(vvs_core PRIVATE -fno-math-errno)
endif()
if(NOT MSVC)
  target_link_libraries(vvs_core PUBLIC m)
endif()
