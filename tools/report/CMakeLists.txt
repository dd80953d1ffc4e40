if(HILSIM_BUILD_TESTS)
  add_test(NAME report.python COMMAND ${HILSIM_PYTHON} -m unittest -v test_hilsim_report
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(report.python PROPERTIES TIMEOUT 120 LABELS report)
  # the PX4 flight-log summary of docs/fidelity.md, on a ULog the test writes
  add_test(NAME report.px4_ulog_summary COMMAND ${HILSIM_PYTHON} -m unittest -v test_px4_ulog_summary
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(report.px4_ulog_summary PROPERTIES TIMEOUT 60 LABELS report)
endif()
