# The team of short.yaml: the M210 sweeps the south face's ground floor and attacks its fire.
datum: [24.4167, 54.4350, 5.0]
takeoff_zone: {min: [-5.0, -13.0], max: [3.0, -11.0]}
robots:
  - {name: m210_1, onboard: ../../../../scenarios/mbzirc2020_c3/onboard/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708,
     mission: short_m210.xml, altitude_band: [2.5, 10.0]}
