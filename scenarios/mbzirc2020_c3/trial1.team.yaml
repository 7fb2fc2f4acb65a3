# The team of trial1.yaml (the paper's Trial 1): SIAR starts first, then the M600.
datum: [24.4167, 54.4350, 5.0]
takeoff_zone: {min: [-5.0, -13.0], max: [3.0, -11.0]}
min_uav_separation_m: 3.0
robots:
  - {name: siar, onboard: onboard/siar.yaml, start: [-7.2, -8.0, 0.0], yaw: 1.5708,
     mission: missions/siar.xml, launch_order: 0, launch_delay_s: 0, landing_zone: [-7.2, -8.0, 0.0]}
  - {name: m600, onboard: onboard/m600.yaml, start: [-4.0, -12.0, 0.0], yaw: 1.5708,
     mission: missions/m600.xml, launch_order: 1, launch_delay_s: 0,
     sector: {min: [-30.0, -20.0], max: [2.0, 25.0]}, altitude_band: [3.5, 14.0], landing_zone: [-4.0, -12.0, 0.0]}
