# Unit tests of core/capture: pairing, mixed frames, recording and replay, MJPEG and YUYV
# decoding, the camera sources' fault handling, SOURCE strings, the synthetic source,
# and fslab-cli cameras / record.
fslab_add_test(capture_unit_test
  SOURCES pairing_test.cpp mixed_test.cpp recording_test.cpp v4l2_decode_test.cpp loss_log_test.cpp
          camera_source_test.cpp source_spec_test.cpp synthetic_source_test.cpp cli_test.cpp
  DEPS fslab_capture)

# Against real GigE Vision peers: arv-fake-gv-camera-0.8 processes in a private network
# namespace (needs root or unprivileged user namespaces).
if(TARGET fslab_capture)
  fslab_add_test(capture_aravis_peer_test
    SOURCES aravis_peer_test.cpp peer_support.cpp
    DEPS fslab_capture
    LABELS peer
    TIMEOUT 600)
  target_compile_definitions(capture_aravis_peer_test PRIVATE
    ARV_FAKE_GV_CAMERA="arv-fake-gv-camera-0.8")
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ARAVIS_T REQUIRED IMPORTED_TARGET aravis-0.8)
  target_link_libraries(capture_aravis_peer_test PRIVATE PkgConfig::ARAVIS_T)
endif()

# The recording-rate measurement script on a short run (docs/performance.md, "Capture").
if(TARGET fslab-cli)
  add_test(NAME capture_recording_rate
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording_rate_test.sh $<TARGET_FILE:fslab-cli> 5)
  # Alone: it measures a rate, and two fake cameras beside other peer tests lost packets on CI.
  set_tests_properties(capture_recording_rate PROPERTIES LABELS peer TIMEOUT 120 RUN_SERIAL TRUE)
endif()
