# The stage executables: one bin/exo-<name> per entry of the stage registry (src/app/stages.cpp, read here for its
# {"exo-<name>", ...} entries), each built from exo_stage.cpp with its cmd, one call of app::stage_main. A new stage
# needs no line here. The runner is bin/exo-pipeline (its command line: src/pipeline/cli.h), which loads configs
# with the registry's checks. The tools are in tools/.
if(TARGET exo_app)
  exo_add_stage(pipeline SOURCE exo_pipeline.cpp LIBS exo_app)
  file(STRINGS ${PROJECT_SOURCE_DIR}/src/app/stages.cpp _entries REGEX "^ *{\"exo-[a-z_-]+\"")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/stages.cpp)
  foreach(entry ${_entries})
    string(REGEX REPLACE "^ *{\"exo-([a-z_-]+)\".*" "\\1" stage "${entry}")
    exo_add_stage(${stage} SOURCE exo_stage.cpp LIBS exo_app)
    if(TARGET exo-${stage})
      target_compile_definitions(exo-${stage} PRIVATE "EXO_STAGE_CMD=\"exo-${stage}\"")
    endif()
  endforeach()
endif()
