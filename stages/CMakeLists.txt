# One thin main per stage executable (bin/exo-<name>); the runner is bin/exo-pipeline.
if(TARGET exo_pipeline)
  exo_add_stage(pipeline SOURCE exo_pipeline.cpp LIBS exo_pipeline)
endif()
