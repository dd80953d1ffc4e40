# geo: WGS-84 geodesy (local NED frames on GeographicLib) and the World
# Magnetic Model, below both the Simulation Engine and the flight software so
# neither needs the other's types. No I/O beyond loading a .COF file on request.
# The WMM coefficient file is compiled in: data/WMM.COF -> magnetic_field_data.cpp.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/WMM.COF HILSIM_WMM_COF_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/data/WMM.COF ${CMAKE_CURRENT_SOURCE_DIR}/magnetic_field_data.cpp.in)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/magnetic_field_data.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/magnetic_field_data.cpp @ONLY)

hilsim_library(geo
  SOURCES geodesy.cpp magnetic_field.cpp ${CMAKE_CURRENT_BINARY_DIR}/magnetic_field_data.cpp
  DEPS hilsim::math
  PRIVATE_DEPS GeographicLib::GeographicLib)
hilsim_tests(geo
  SOURCES test/geodesy_test.cpp test/magnetic_field_test.cpp
  DEPS hilsim::geo GeographicLib::GeographicLib)
