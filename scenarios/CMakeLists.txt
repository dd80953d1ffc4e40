# every shipped scenario must validate
if(HILSIM_BUILD_TESTS)
  file(GLOB scenario_files ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
  foreach(f ${scenario_files})
    get_filename_component(n ${f} NAME_WE)
    add_test(NAME scenario.validate.${n} COMMAND hilsim validate ${f})
    set_tests_properties(scenario.validate.${n} PROPERTIES LABELS scenarios TIMEOUT 30)
  endforeach()
endif()

# the reference autopilot end to end: a node-mavlink GCS flies missions through the core's router
if(HILSIM_BUILD_TESTS AND TARGET hilsim-autopilot)
  add_test(NAME mission.node_gcs_three_vehicles
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/mission_test.sh ${PROJECT_BINARY_DIR} 3 24550 24560)
  set_tests_properties(mission.node_gcs_three_vehicles PROPERTIES LABELS mission TIMEOUT 200)
  # the same mission in worlds/obstacles.xml (world in-process): flown, and not one collision
  add_test(NAME mission.obstacles_world_three_vehicles
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/mission_test.sh ${PROJECT_BINARY_DIR} 3 24552 24580 obstacles.xml)
  # a mission at 3 m that runs into wall_east: the hit is logged with the wall's name and normal
  add_test(NAME world.mission_into_a_wall_is_logged
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/world_collision_test.sh ${PROJECT_BINARY_DIR} 24554 24590)
  # the same two with the world in a hilsim-world process (world protocol on loopback)
  add_test(NAME mission.obstacles_world_three_vehicles_remote
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/mission_test.sh ${PROJECT_BINARY_DIR} 3 24556 24600 obstacles.xml)
  set_tests_properties(mission.obstacles_world_three_vehicles_remote PROPERTIES ENVIRONMENT REMOTE=24720)
  add_test(NAME world.mission_into_a_wall_is_logged_remote
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/world_collision_test.sh ${PROJECT_BINARY_DIR} 24558 24610)
  set_tests_properties(world.mission_into_a_wall_is_logged_remote PROPERTIES ENVIRONMENT REMOTE=24721)
  set_tests_properties(mission.obstacles_world_three_vehicles world.mission_into_a_wall_is_logged
                       mission.obstacles_world_three_vehicles_remote world.mission_into_a_wall_is_logged_remote
                       PROPERTIES LABELS "mission;world" TIMEOUT 200)
  # the same mission over a ground-station link that loses 15 % of the frames each way, duplicates
  # and reorders 3 % and delays them 30..50 ms: the mission protocol's retries get it through
  add_test(NAME mission.node_gcs_lossy_link
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/mission_test.sh ${PROJECT_BINARY_DIR} 2 24804 24820)
  set_tests_properties(mission.node_gcs_lossy_link PROPERTIES LABELS "mission;faults" TIMEOUT 200 ENVIRONMENT
                       "IMPAIR={loss_pct: 15, duplicate_pct: 3, reorder_pct: 3, latency_ms: 30, jitter_ms: 20}")
  # kill -9 one of two hovering autopilots: its vehicle falls (motors off, still stepped), the other holds;
  # a new autopilot process on the port resumes lockstep and flies it again (scripts/restart_test.sh)
  add_test(NAME restart.autopilot_killed_mid_flight_and_restarted
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/restart_test.sh ${PROJECT_BINARY_DIR} 24830 24831 24835)
  set_tests_properties(restart.autopilot_killed_mid_flight_and_restarted PROPERTIES LABELS "faults;mission" TIMEOUT 200)
  # hilsim-world killed and started again mid-run: the core steps on without contacts, then gets its vehicle back
  add_test(NAME restart.world_process_killed_and_restarted
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/world_restart_test.sh ${PROJECT_BINARY_DIR} 24862)
  set_tests_properties(restart.world_process_killed_and_restarted PROPERTIES LABELS "faults;world" TIMEOUT 120)
  # hilsim run killed with SIGKILL: its streamed timing and truth logs hold rows up to the kill, and
  # `hilsim report` reads them; one that crashes (SIGSEGV) prints a backtrace (scripts/killed_run_logs_test.sh)
  add_test(NAME restart.killed_or_crashed_run_keeps_its_logs
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/killed_run_logs_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(restart.killed_or_crashed_run_keeps_its_logs PROPERTIES LABELS "faults;report" TIMEOUT 60)
  # MAVLink 2 signing on the GCS link: a signing node-mavlink GCS is answered, signed; its unsigned request is
  # rejected and counted; a key file others can read is refused (scripts/signing_test.sh)
  add_test(NAME security.signed_ground_station_link
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/signing_test.sh ${PROJECT_BINARY_DIR} 24840 24845)
  set_tests_properties(security.signed_ground_station_link PROPERTIES LABELS "security;mission" TIMEOUT 120)
  # the scenario's faults: list: GPS loss / jamming on one of two vehicles at sim 30 s, its
  # failsafe lands and disarms it, the other flies on (scripts/fault_test.sh)
  add_test(NAME faults.gps_loss_lands_one_vehicle_only
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/fault_test.sh ${PROJECT_BINARY_DIR} 24800 24810 "fault: gps_loss")
  add_test(NAME faults.gps_jamming_lands_one_vehicle_only
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/fault_test.sh ${PROJECT_BINARY_DIR} 24802 24815 "fault: gps_jamming")
  set_tests_properties(faults.gps_loss_lands_one_vehicle_only faults.gps_jamming_lands_one_vehicle_only
                       PROPERTIES LABELS "faults;mission" TIMEOUT 200)
endif()

# the paper's case study end to end (scripts/demo.sh, the README's main
# command): the reference autopilot, hilsim-companion on the rendered camera,
# a node-mavlink ground station; each prints its landing error and passes
# only within the error target. Serial: fixed ports, and the renderer wants
# the CPU.
if(HILSIM_BUILD_TESTS AND TARGET hilsim-companion AND TARGET hilsim-autopilot)
  set(demo ${PROJECT_SOURCE_DIR}/scripts/demo.sh --no-setup --build ${PROJECT_BINARY_DIR})
  set(cs_out ${PROJECT_BINARY_DIR}/test-out)
  # the paper's geometry (2 m N, 6 m E, 12 m), LANDING_TARGET to the autopilot's precision landing
  add_test(NAME case_study.vision_landing_landing_target COMMAND ${demo} --out ${cs_out}/cs-landing-target)
  # the same with the paper's own method: the companion flies the descent (offboard setpoints)
  add_test(NAME case_study.vision_landing_offboard COMMAND ${demo} --guidance offboard --out ${cs_out}/cs-offboard)
  # another approach point (the pad 4 m N, 3 m E of it, 10 m up) in a stronger wind
  add_test(NAME case_study.offset_approach_stronger_wind
           COMMAND ${demo} --approach -4,-3,10 --wind 3.0,-2.0 --seed 17 --max-error-cm 8 --out ${cs_out}/cs-offset-wind)
  # someone walks back and forth across the pad during the landing (the pad partly hidden)
  add_test(NAME case_study.walker_crosses_the_pad COMMAND ${demo} --crossing --out ${cs_out}/cs-crossing)
  # the same landing at dusk (a low, warm sun) and in fog (every preset is in the detector's tests)
  add_test(NAME case_study.vision_landing_at_dusk COMMAND ${demo} --lighting dusk --out ${cs_out}/cs-dusk)
  add_test(NAME case_study.vision_landing_in_fog COMMAND ${demo} --lighting fog --out ${cs_out}/cs-fog)
  # and under the other presets: a morning sun, an overcast sky, night (the vehicle's own light is the scene's)
  add_test(NAME case_study.vision_landing_in_the_morning COMMAND ${demo} --lighting morning --out ${cs_out}/cs-morning)
  add_test(NAME case_study.vision_landing_overcast COMMAND ${demo} --lighting overcast --out ${cs_out}/cs-overcast)
  add_test(NAME case_study.vision_landing_at_night COMMAND ${demo} --lighting night --out ${cs_out}/cs-night)
  # the companion killed (SIGKILL) in the descent and started again: the new one finds the pad and the landing ends on it
  add_test(NAME case_study.companion_killed_and_restarted
           COMMAND ${demo} --restart-companion 30 --out ${cs_out}/cs-companion-restart)
  # three vehicles on three pads at once, three companions, one ground station
  add_test(NAME case_study.three_vehicles_three_pads
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/case_study_fleet.sh --build ${PROJECT_BINARY_DIR} --out ${cs_out}/cs-fleet)
  set_tests_properties(case_study.vision_landing_landing_target case_study.vision_landing_offboard
                       case_study.offset_approach_stronger_wind case_study.walker_crosses_the_pad
                       case_study.vision_landing_at_dusk case_study.vision_landing_in_fog
                       case_study.vision_landing_in_the_morning case_study.vision_landing_overcast
                       case_study.vision_landing_at_night case_study.companion_killed_and_restarted
                       case_study.three_vehicles_three_pads
                       PROPERTIES LABELS case_study TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# an unmodified ArduCopter SITL (HILSIM_ARDUPILOT_DIR, docs/autopilots/ardupilot.md) on the
# JSON link: GUIDED takeoff to 5 m, 10 s hold within 0.5 m, land, disarm; skipped (77) without it
if(HILSIM_BUILD_TESTS AND TARGET hilsim)
  add_test(NAME ardupilot.copter_guided_takeoff_hold
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/ardupilot_sitl_test.sh ${PROJECT_BINARY_DIR} 4)
  # `hilsim run --ardupilot` launches ArduCopter; a mission through the mission protocol
  # (takeoff, 12 m square, land) on the shipped scenario, and on a fleet of three
  add_test(NAME ardupilot.copter_mission_launched_by_hilsim
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/ardupilot_mission_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR}/scenarios/iris_ardupilot_json.yaml 1 4)
  add_test(NAME ardupilot.fleet_of_three_launched_by_hilsim
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/ardupilot_mission_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR}/scenarios/iris_ardupilot_fleet3.yaml 3 2)
  # no ground station: ArduCopter boots alone and the vehicle list shows it (SERIAL2 telemetry)
  add_test(NAME ardupilot.boots_without_a_ground_station
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/ardupilot_no_gcs_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(ardupilot.copter_guided_takeoff_hold ardupilot.copter_mission_launched_by_hilsim
                       ardupilot.fleet_of_three_launched_by_hilsim ardupilot.boots_without_a_ground_station PROPERTIES
    LABELS ardupilot TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK udp9002)
endif()

# the live view in Debian's chromium (playwright-core): the page, the vehicle
# where the simulation puts it, the GCS's armed/mode in the list, the camera
# feed, WASD driving, the GPS-loss button, the control API's 4xx answers
if(HILSIM_BUILD_TESTS AND TARGET hilsim AND TARGET hilsim-autopilot)
  add_test(NAME web.view_in_chromium
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/web_view_test.sh ${PROJECT_BINARY_DIR} 24740 24745
                   ${PROJECT_BINARY_DIR}/test-out/web)
  set_tests_properties(web.view_in_chromium PROPERTIES LABELS web TIMEOUT 240 RUN_SERIAL TRUE)
endif()

# an independent ground station (node-mavlink) finds the camera through the
# router, gets its stream URI and takes two geotagged pictures
if(HILSIM_BUILD_TESTS AND TARGET hilsim)
  add_test(NAME camera.ground_station_discovers_and_captures
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/camera_gcs_test.sh ${PROJECT_BINARY_DIR} 24750 24751)
  set_tests_properties(camera.ground_station_discovers_and_captures PROPERTIES LABELS camera TIMEOUT 120)
endif()

# a real PX4 SITL (HILSIM_PX4_BUILD, docs/autopilots/px4.md) flies the shipped
# presets with a first-sender ground station; skipped (exit 77) without it
if(HILSIM_BUILD_TESTS AND TARGET hilsim)
  add_test(NAME px4.iris_mission_first_sender_gcs
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_sitl_test.sh ${PROJECT_BINARY_DIR} iris)
  add_test(NAME px4.x500_mission_first_sender_gcs
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_sitl_test.sh ${PROJECT_BINARY_DIR} x500
                   ${PROJECT_SOURCE_DIR}/scenarios/px4/x500.env)
  add_test(NAME px4.x500_mission_in_obstacles_world
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_sitl_test.sh ${PROJECT_BINARY_DIR} x500
                   ${PROJECT_SOURCE_DIR}/scenarios/px4/x500.env)
  set_tests_properties(px4.x500_mission_in_obstacles_world PROPERTIES ENVIRONMENT WORLD=obstacles.xml)
  add_test(NAME px4.fleet_of_three_launched_by_hilsim
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_fleet_test.sh ${PROJECT_BINARY_DIR})
  # PX4 killed with SIGKILL while hovering: the vehicle falls (motors off, still stepped); a new PX4 resumes lockstep
  add_test(NAME px4.killed_mid_flight_and_restarted
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_restart_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(px4.iris_mission_first_sender_gcs px4.x500_mission_first_sender_gcs px4.x500_mission_in_obstacles_world
                       px4.fleet_of_three_launched_by_hilsim px4.killed_mid_flight_and_restarted PROPERTIES
    LABELS px4 TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK udp14550)
  # the case study with PX4's own precision landing, and with the companion flying offboard
  if(TARGET hilsim-companion)
    add_test(NAME px4.case_study_vision_landing
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_case_study_test.sh ${PROJECT_BINARY_DIR})
    add_test(NAME px4.case_study_vision_landing_offboard
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/px4_case_study_test.sh ${PROJECT_BINARY_DIR} --guidance offboard)
    set_tests_properties(px4.case_study_vision_landing px4.case_study_vision_landing_offboard PROPERTIES
      LABELS "px4;case_study" TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
  endif()
endif()
