# One thin main per stage executable (bin/exo-<name>); the runner is bin/exo-pipeline.
if(TARGET exo_pipeline)
  exo_add_stage(pipeline SOURCE exo_pipeline.cpp LIBS exo_pipeline)
endif()
if(TARGET exo_sim AND TARGET exo_io)
  exo_add_stage(sim SOURCE exo_sim.cpp LIBS exo_sim exo_io)
  target_compile_definitions(exo-sim PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
