name: minimal
vehicle: iris
duration_s: 1
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
