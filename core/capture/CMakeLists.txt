# fslab_capture: live stereo capture behind one frame-source interface — Aravis (GigE
# Vision, USB3 Vision) and V4L2 cameras, mixed single-camera frames, stereo pairing by
# timestamp, recording folders and their replay, and a synthetic scene source.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)

set(capture_sources frame_source.cpp pairing.cpp detached_jobs.cpp camera_source.cpp
  aravis_camera.cpp v4l2_camera.cpp recording_writer.cpp replay_source.cpp synthetic_source.cpp
  source_spec.cpp loss_log.cpp)
# The recording folder reader lives in core/io; build it here until fslab_io lists it.
get_target_property(io_sources fslab_io SOURCES)
if(NOT "recording.cpp" IN_LIST io_sources)
  list(APPEND capture_sources ${PROJECT_SOURCE_DIR}/core/io/recording.cpp)
endif()

fslab_add_library(capture SOURCES ${capture_sources}
  DEPS fslab_synth fslab_io fslab_util ${OpenCV_LIBS} Threads::Threads
  PRIVATE_DEPS PkgConfig::ARAVIS)
