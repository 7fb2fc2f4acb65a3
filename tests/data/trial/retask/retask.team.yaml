# The team of retask.yaml: m210_1 (the reporter) has no Offered* trees in its mission file, so it
# refuses the offer; m210_2 (the helper) includes offered.xml and so has OfferedFacadeFire.
datum: [24.4167, 54.4350, 5.0]
takeoff_zone: {min: [-5.0, -13.0], max: [3.0, -11.0]}
robots:
  - {name: m210_1, onboard: ../../../../scenarios/mbzirc2020_c3/onboard/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708,
     mission: retask_reporter.xml, launch_order: 0, altitude_band: [2.0, 4.5]}
  - {name: m210_2, onboard: ../../../../scenarios/mbzirc2020_c3/onboard/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708,
     mission: retask_helper.xml, launch_order: 1, launch_delay_s: 5, altitude_band: [6.0, 10.0]}
