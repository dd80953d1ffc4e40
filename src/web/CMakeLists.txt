# The live view (docs/web.md): the HTTP + WebSocket server inside the hilsim
# process (Boost.Beast, header-only from libboost-dev; JSON with
# nlohmann-json), the view model and the control API; and the page itself,
# bundled from page/ with esbuild (npm) into build/share/hilsim/web.
include(GNUInstallDirs)
find_path(HILSIM_BEAST_INCLUDE boost/beast.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
hilsim_library(web
  SOURCES view_model.cpp control_api.cpp web_server.cpp
  DEPS hilsim::runtime hilsim::world hilsim::camera_client hilsim::io hilsim::common
  PRIVATE_DEPS nlohmann_json::nlohmann_json hilsim_opencv ${HILSIM_OPENCV_IMGCODECS})
target_include_directories(hilsim_web SYSTEM PRIVATE ${HILSIM_BEAST_INCLUDE})
hilsim_tests(web
  SOURCES test/control_api_test.cpp test/web_server_test.cpp
  DEPS hilsim::web nlohmann_json::nlohmann_json
  TIMEOUT 120)

# the page: page/src/main.js and its npm packages (three, uplot) in one
# bundle; `scripts/setup.sh` runs npm ci in page/ (esbuild comes with it)
set(page ${CMAKE_CURRENT_SOURCE_DIR}/page)
set(out ${HILSIM_BUILD_DATA_DIR}/web)
set(esbuild ${page}/node_modules/.bin/esbuild)
if(NOT EXISTS ${esbuild})
  message(FATAL_ERROR "web view: ${esbuild} is missing; run scripts/setup.sh (npm ci in src/web/page)")
endif()
file(GLOB page_sources CONFIGURE_DEPENDS ${page}/src/*.js)
add_custom_command(
  OUTPUT ${out}/app.js ${out}/index.html ${out}/style.css ${out}/uPlot.min.css
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
  COMMAND ${esbuild} ${page}/src/main.js --bundle --format=esm --minify --sourcemap --target=es2020
          --log-level=warning --outfile=${out}/app.js
  COMMAND ${CMAKE_COMMAND} -E copy ${page}/index.html ${page}/style.css ${out}/
  COMMAND ${CMAKE_COMMAND} -E copy ${page}/node_modules/uplot/dist/uPlot.min.css ${out}/
  DEPENDS ${page_sources} ${page}/index.html ${page}/style.css ${page}/package-lock.json
  COMMENT "web view: bundling the page (esbuild)"
  VERBATIM)
add_custom_target(hilsim_web_page ALL DEPENDS ${out}/app.js)
install(DIRECTORY ${out}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/web)
# libFuzzer target, clang only: cmake --preset fuzz; and its CI smoke run (fuzz_smoke.control_api_fuzz)
hilsim_fuzz(control_api_fuzz SOURCE fuzz/control_api_fuzz.cpp LIBRARY web CORPUS fuzz/corpus)

# the page's level of detail in node (three.js without WebGL): which vehicles
# are drawn detailed or simple as the camera moves, each slot's pose and colour
if(HILSIM_BUILD_TESTS)
  find_program(HILSIM_NODE node REQUIRED)
  add_test(NAME web.fleet_level_of_detail COMMAND ${HILSIM_NODE} --no-warnings ${page}/test/fleet_lod_test.mjs)
  set_tests_properties(web.fleet_level_of_detail PROPERTIES LABELS web TIMEOUT 60)
endif()
