exo_add_test(control/sensor_history LIBS exo_control)
exo_add_test(control/gait_state LIBS exo_control)
exo_add_test(control/parameters LIBS exo_control)
exo_add_test(control/gh2010 LIBS exo_control exo_io)
