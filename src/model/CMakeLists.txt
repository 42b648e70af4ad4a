# model: ModelSpec (immutable, SI) + loader from a config tree + validation + subject/pathology application,
# and planar forward kinematics of a spec (no Simbody). Uses only core.
file(GLOB _model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
exo_add_module(model
  SOURCES ${_model_sources}
  DEPS exo_core)
