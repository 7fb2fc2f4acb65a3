# What the team knows before the default trial and how it plays it: the map frame's datum, the
# shared take-off zone and, per robot, its onboard configuration, surveyed start pose, mission,
# launch order and delay, sector and altitude band (kept when the team state is stale) and
# landing zone (robots and the station read this, never default.yaml).
datum: [24.4167, 54.4350, 5.0]
takeoff_zone: {min: [-5.0, -13.0], max: [3.0, -11.0]}
min_uav_separation_m: 3.0
robots:
  - {name: m600, onboard: onboard/m600.yaml, start: [-4.0, -12.0, 0.0], yaw: 1.5708,
     mission: missions/default_m600.xml, launch_order: 1, launch_delay_s: 0,
     sector: {min: [-30.0, -20.0], max: [30.0, 25.0]}, altitude_band: [2.0, 5.0], landing_zone: [-4.0, -12.0, 0.0]}
  - {name: m210_1, onboard: onboard/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708,
     mission: missions/default_m210_floor2.xml, launch_order: 2, launch_delay_s: 10,
     sector: {min: [-2.0, -20.0], max: [12.0, 12.0]}, altitude_band: [9.5, 14.0], landing_zone: [-1.0, -12.0, 0.0]}
  - {name: m210_2, onboard: onboard/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708,
     mission: missions/default_m210_floor1.xml, launch_order: 3, launch_delay_s: 10,
     sector: {min: [-5.0, -20.0], max: [12.0, 15.0]}, altitude_band: [5.5, 9.0], landing_zone: [2.0, -12.0, 0.0]}
  - {name: siar, onboard: onboard/siar.yaml, start: [-7.2, -8.0, 0.0], yaw: 1.5708,
     mission: missions/default_siar.xml, launch_order: 0, launch_delay_s: 0, landing_zone: [-7.2, -8.0, 0.0]}
