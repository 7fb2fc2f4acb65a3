# The team of outage.yaml: each M210 keeps to its own part of the south face (its sector) and its
# own height band when it cannot hear the station.
datum: [24.4167, 54.4350, 5.0]
takeoff_zone: {min: [-5.0, -13.0], max: [3.0, -11.0]}
robots:
  - {name: m210_1, onboard: ../../../../scenarios/mbzirc2020_c3/onboard/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708,
     mission: short_m210.xml, launch_order: 0, sector: {min: [-6.0, -14.0], max: [4.5, -1.0]}, altitude_band: [2.0, 4.5]}
  - {name: m210_2, onboard: ../../../../scenarios/mbzirc2020_c3/onboard/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708,
     mission: outage_m210_2.xml, launch_order: 1, launch_delay_s: 5, sector: {min: [-6.0, -14.0], max: [14.0, -1.0]}, altitude_band: [6.0, 10.0]}
