exo_add_test(report/report_stage LIBS exo_report exo_metrics exo_io LABELS stage)
if(TARGET test_report_report_stage)
  add_dependencies(test_report_report_stage exo-metrics exo-render exo-report exo-pipeline)
endif()
