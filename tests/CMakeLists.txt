# Each tests/<module>/ with a CMakeLists.txt registers its tests with exo_add_test (labels unit, stage, slow).
file(GLOB _test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _test_dirs)
foreach(d ${_test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()

# The module table of docs/architecture.md (who may use whom), checked over every include of src/.
add_test(NAME module_layers COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/src -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(module_layers PROPERTIES LABELS unit)
