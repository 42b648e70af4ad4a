exo_add_test(report/report LIBS exo_report)
exo_add_test(report/sweep LIBS exo_report exo_io)
exo_add_test(report/statistics LIBS exo_report)
exo_add_test(report/limitations LIBS exo_report exo_io)
