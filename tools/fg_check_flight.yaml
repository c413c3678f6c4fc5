# The flight tools/fg_check.py streams to a real FlightGear: over PHNL (the packaged
# scenery), climb to 10 m, fly to (20, 10, 15) m facing 60 deg from east (heading 30 deg),
# hover there. Not under scenarios/: it needs --flightgear and a FlightGear to be useful.
name: fg_check_flight
vehicle: iris
duration_s: 16
seed: 4
world: {home: {lat_deg: 21.3187, lon_deg: -157.9225, alt_m: 4}}
controller: {type: cascaded, estimator: truth}
timeline:
  - {at_s: 0.5, takeoff: {altitude_m: 10}}
  - {at_s: 5, goto: {position_m: [20, 10, 15], yaw_deg: 60, speed_mps: 4}}
expect:
  - {metric: crashed, equals: false}
