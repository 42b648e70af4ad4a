# exorehab — top-level build. Package discovery follows ../shared/reference/toolchain.md (measured on Debian 12).
cmake_minimum_required(VERSION 3.25)
project(exorehab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# AVX2+FMA is the measured optimum for the Eigen MLPs on this machine kind; AVX-512 was 2x slower (toolchain.md §7).
# Applied project-wide: mixing SIMD flags across TUs that instantiate the same Eigen templates is an ODR hazard.
set(EXO_MARCH "x86-64-v3" CACHE STRING "Target for -march= (empty: compiler default)")
if(EXO_MARCH)
  add_compile_options(-march=${EXO_MARCH})
endif()

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(Simbody 3.7 CONFIG QUIET)
find_package(Ceres 2.1 CONFIG QUIET)

# Debian's Simbody is built without NDEBUG and its headers change class layout with NDEBUG: every TU must then be
# compiled without NDEBUG (toolchain.md §2.0). A Release-rebuilt Simbody needs the opposite (§2.6).
if(Simbody_FOUND)
  get_target_property(_simtk_common_lib SimTKcommon LOCATION)
  execute_process(COMMAND nm -D --defined-only "${_simtk_common_lib}" OUTPUT_VARIABLE _simtk_syms ERROR_QUIET)
  if(_simtk_syms MATCHES "validatePrerequisiteVersions")
    set(EXO_NDEBUG OFF)
  else()
    set(EXO_NDEBUG ON)
  endif()
else()
  set(EXO_NDEBUG OFF)
endif()
foreach(v CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_MINSIZEREL
          CMAKE_C_FLAGS_RELEASE CMAKE_C_FLAGS_RELWITHDEBINFO CMAKE_C_FLAGS_MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" ${v} "${${v}}")
endforeach()
if(EXO_NDEBUG)
  add_compile_definitions(NDEBUG)
endif()
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")

# Warnings apply to our own code only (third-party headers come in as -isystem through imported targets).
set(EXO_WARNINGS -Wall -Wextra -Wpedantic)

# The git revision is read at run time by the provenance code (src/io); the build only fixes the program version.
set(EXO_VERSION ${PROJECT_VERSION})

# exo_add_module(<name> SOURCES ... [DEPS ...]): the static library exo_<name> for src/<name>/.
function(exo_add_module name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(exo_${name} STATIC ${A_SOURCES})
  target_include_directories(exo_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(exo_${name} PRIVATE ${EXO_WARNINGS})
  target_compile_definitions(exo_${name} PRIVATE EXO_VERSION="${EXO_VERSION}")
  target_link_libraries(exo_${name} PUBLIC ${A_DEPS})
endfunction()

# exo_add_stage(<name> SOURCE file LIBS ...): the stage executable bin/exo-<name>.
function(exo_add_stage name)
  cmake_parse_arguments(A "" "SOURCE" "LIBS" ${ARGN})
  add_executable(exo-${name} ${A_SOURCE})
  target_compile_options(exo-${name} PRIVATE ${EXO_WARNINGS})
  target_link_libraries(exo-${name} PRIVATE ${A_LIBS})
endfunction()

include(CTest)
include(GoogleTest)
# exo_add_test(<module>/<file> LIBS ... [LABELS ...] [TIMEOUT s]): tests/<module>/<file>_test.cpp.
function(exo_add_test path)
  cmake_parse_arguments(A "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  string(REPLACE "/" "_" tname "test_${path}")
  add_executable(${tname} ${PROJECT_SOURCE_DIR}/tests/${path}_test.cpp)
  target_compile_options(${tname} PRIVATE ${EXO_WARNINGS})
  target_link_libraries(${tname} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${tname} PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              EXO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT A_LABELS)
    set(A_LABELS unit)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${tname} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# Every module folder with a CMakeLists.txt takes part; modules are ordered so that users come after providers.
set(EXO_MODULE_ORDER core io model muscle contact sim control tune rl env metrics render pipeline)
foreach(m ${EXO_MODULE_ORDER})
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${m}/CMakeLists.txt)
    add_subdirectory(src/${m})
  endif()
endforeach()
add_subdirectory(stages)
add_subdirectory(tests)
add_subdirectory(bench)
