# sim: the only Simbody user (DESIGN.md). Built when Simbody and the model/muscle/contact modules exist.
if(Simbody_FOUND AND TARGET exo_model AND TARGET exo_muscle AND TARGET exo_contact)
  exo_add_module(sim
    SOURCES sim.cpp
            state_io.cpp
            queries.cpp
            options.cpp
            forces.cpp
            build_system.cpp
            integrators.cpp
            cmaes.cpp
    DEPS exo_model exo_muscle exo_contact SimTKsimbody)
endif()
