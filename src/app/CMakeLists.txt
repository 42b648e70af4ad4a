# app: the top module, which may use every module: the stage registry (each stage executable's check and run, shared
# by validation and the stage mains), the load hooks every config load uses, and the runs that need farm, report or
# pipeline (the sweep's farmed jobs, the report's documents and publishing). Needs the whole stack.
if(TARGET exo_study AND TARGET exo_pipeline AND TARGET exo_farm AND TARGET exo_report)
  exo_add_module(app
    SOURCES stages.cpp sweep_stage.cpp report_stage.cpp report_facts.cpp
    DEPS exo_study exo_pipeline exo_farm exo_report exo_stage exo_io exo_core)
endif()
