exo_add_test(metrics/features LIBS exo_metrics)
exo_add_test(metrics/gait_events LIBS exo_metrics)
exo_add_test(metrics/dtw LIBS exo_metrics)
