# Real autopilots in the loop (issue 13): the MAVLink codec PX4 SITL and a ground station
# speak (mavlink/), and ArduPilot's JSON physics backend (ardupilot/).
add_subdirectory(mavlink)
add_subdirectory(ardupilot)
