# One thin main per pipeline stage executable (bin/exo-<name>); the runner is bin/exo-pipeline. Each stage main
# reads its context and calls one function of src/study (the tools are in tools/).
# exo-pipeline validates with the stages' own readers (study::check_config) where the study layer is built.
if(TARGET exo_pipeline AND TARGET exo_study)
  exo_add_stage(pipeline SOURCE exo_pipeline.cpp LIBS exo_pipeline exo_study exo_report exo_io)
  target_compile_definitions(exo-pipeline PRIVATE EXO_PIPELINE_STUDY_CHECK)
elseif(TARGET exo_pipeline)
  exo_add_stage(pipeline SOURCE exo_pipeline.cpp LIBS exo_pipeline exo_report exo_io)
endif()
if(TARGET exo_study AND TARGET exo_pipeline)
  foreach(stage tune expert train evaluate metrics render)
    string(REPLACE "-" "_" _src "exo_${stage}.cpp")
    exo_add_stage(${stage} SOURCE ${_src} LIBS exo_study exo_pipeline)
  endforeach()
endif()
if(TARGET exo_report AND TARGET exo_io AND TARGET exo_pipeline)
  exo_add_stage(report SOURCE exo_report.cpp LIBS exo_report exo_io exo_pipeline)
endif()
