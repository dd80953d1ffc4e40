# Environment and sensor models (included by CMakeLists.txt).
# (geodesy and the magnetic model live in src/geo)

list(APPEND SIM_SOURCES
  world_query.cpp
  atmosphere.cpp
  wind.cpp
  environment.cpp
  sensor_noise.cpp
  imu.cpp
  magnetometer.cpp
  barometer.cpp
  gps.cpp
  airspeed.cpp
  rangefinder.cpp
  optical_flow.cpp
  sensor_suite.cpp
  sensor_config.cpp)
list(REMOVE_DUPLICATES SIM_SOURCES)

list(APPEND SIM_TESTS
  test/atmosphere_test.cpp
  test/wind_test.cpp
  test/environment_test.cpp
  test/sensor_noise_test.cpp
  test/imu_test.cpp
  test/magnetometer_test.cpp
  test/barometer_test.cpp
  test/gps_test.cpp
  test/airspeed_test.cpp
  test/rangefinder_test.cpp
  test/optical_flow_test.cpp
  test/sensor_suite_test.cpp
  test/sensor_config_test.cpp)
