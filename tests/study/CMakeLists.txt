if(TARGET exo_study)
  exo_add_test(study/subject LIBS exo_study)
  exo_add_test(study/episodes LIBS exo_study)
  exo_add_test(study/evaluation LIBS exo_study)
  exo_add_test(study/figures LIBS exo_study)
  exo_add_test(study/pd_tracking LIBS exo_study)
  exo_add_test(study/pd_tuning LIBS exo_study)
  exo_add_test(study/robustness LIBS exo_study)
endif()
# Each options struct's key set equals its schema rule's: the two cannot drift.
if(TARGET exo_study AND TARGET exo_pipeline)
  exo_add_test(study/options LIBS exo_study exo_pipeline)
endif()
if(TARGET exo_app)
  # Validation with the stages' own readers (app::check_config: the registry's checks), named cases and a seeded
  # fuzz of pipeline.yaml.
  exo_add_test(study/check LIBS exo_app)
  exo_add_test(study/config_fuzz LIBS exo_app TIMEOUT 120)
  # Hostile inputs and overrides: short messages that never quote a file, the input policy, size caps.
  exo_add_test(study/hostile_inputs LIBS exo_app TIMEOUT 120)
  if(TARGET exo-pipeline)
    add_dependencies(test_study_check exo-pipeline)
  endif()
endif()
