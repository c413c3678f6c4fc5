# For the independent raw-protocol client of hil_test.cc, which holds 2 m on its own (it
# ignores the set point: raw carries none). The timeline only arms the link.
name: raw_pd_hover
vehicle: fg_quad
duration_s: 10
seed: 5
controller: {type: external, link: {protocol: raw, peer: "127.0.0.1:9", startup_timeout_s: 20, timeout_s: 2}}
timeline:
  - {at_s: 0, arm: true}
expect:
  - {metric: crashed, equals: false}
