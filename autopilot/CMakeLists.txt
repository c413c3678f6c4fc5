# Real autopilots in the loop (issue 13): ArduPilot's JSON physics backend; the MAVLink
# codec (mavlink/) joins it.
add_subdirectory(ardupilot)
