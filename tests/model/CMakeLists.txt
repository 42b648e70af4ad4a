exo_add_test(model/model_spec LIBS exo_model exo_io)
exo_add_test(model/kinematics LIBS exo_model exo_io)
