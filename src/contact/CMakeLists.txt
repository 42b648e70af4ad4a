# contact: pure ground-contact kernels (Hunt-Crossley sphere vs plane with Simbody's friction law); no Simbody.
file(GLOB _contact_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
exo_add_module(contact
  SOURCES ${_contact_sources}
  DEPS exo_core)
