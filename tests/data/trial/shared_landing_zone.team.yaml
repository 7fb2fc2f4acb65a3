# Two robots told to land in one zone (brigade trial must refuse it before simulating).
datum: [24.4167, 54.4350, 5.0]
robots:
  - {name: m600, onboard: ../../../scenarios/mbzirc2020_c3/onboard/m600.yaml, start: [-4.0, -12.0, 0.0], yaw: 1.5708,
     mission: ../../../scenarios/mbzirc2020_c3/missions/m600.xml, landing_zone: [-7.0, -8.5, 0.0]}
  - {name: siar, onboard: ../../../scenarios/mbzirc2020_c3/onboard/siar.yaml, start: [-7.2, -8.0, 0.0], yaw: 1.5708,
     mission: ../../../scenarios/mbzirc2020_c3/missions/siar.xml}
