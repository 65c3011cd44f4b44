# Session files: every part round-trips, paths move with the folder, bad files are named.
fslab_add_test(session_test SOURCES session_test.cpp DEPS fslab_session)
