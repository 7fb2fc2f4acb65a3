# The outage trial of the default ctest run: two M210s on the tower's south face, one fire each,
# and the station cut off from everyone for 60 s while both fly.
name: outage_trial
arena: ../../../../scenarios/mbzirc2020_c3/arena.yaml
seed: 4
duration_s: 200
physics_rate_hz: 100
geo_origin: [24.4167, 54.4350, 5.0]
wind: {mean: [0.0, 0.0, 0.0], gust_stddev: 0.0}
variant: challenge3
fire_placement: fixed
fires:
  - {name: facade_south_0, kind: facade, floor: 0, position: [2.0, 0.6, 2.5], normal: [0, -1, 0], flame: true}
  - {name: facade_south_1, kind: facade, floor: 1, position: [8.0, 0.6, 7.5], normal: [0, -1, 0], flame: true}
takeoff_zone: {min: [-5.0, -13.0, 0.0], max: [3.0, -11.0, 0.0]}
comm_outages:
  - {start_s: 15, duration_s: 60, host: station}
robots:
  - {name: m210_1, profile: ../../../../scenarios/mbzirc2020_c3/robots/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708}
  - {name: m210_2, profile: ../../../../scenarios/mbzirc2020_c3/robots/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708}
