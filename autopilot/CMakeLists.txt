# Real autopilots in the loop (issue 13): the MAVLink codec PX4 SITL and a ground station
# speak.
add_subdirectory(mavlink)
