exo_add_test(report/report LIBS exo_report)
