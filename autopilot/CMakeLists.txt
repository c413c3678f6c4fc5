# Real autopilots in the loop (issue 13): the MAVLink codec PX4 SITL and a ground station
# speak (mavlink/), what the backends share (common/: the firmware process), PX4's
# simulator_mavlink server (px4/) and ArduPilot's JSON physics backend (ardupilot/).
add_subdirectory(mavlink)
add_subdirectory(common)
add_subdirectory(px4)
add_subdirectory(ardupilot)
