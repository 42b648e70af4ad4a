# muscle: pure Hill-type kernels (Hyfydy m2012fast curves, elastic tendon + pennation + damping, fibre
# equilibrium, OpenSim3 activation dynamics, Wang2012/Uchida2016 metabolics, straight-line path geometry).
file(GLOB _muscle_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
exo_add_module(muscle
  SOURCES ${_muscle_sources}
  DEPS exo_core)
