# Benchmarks print figures; they are built with the project and never run by CTest.
# Each bench/<name>.cpp becomes bin/bench_<name> when bench/<name>.cmake names its libraries.
file(GLOB _bench_defs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT _bench_defs)
foreach(f ${_bench_defs})
  include(${f})
endforeach()
