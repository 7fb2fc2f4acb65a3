# The short trial of the default ctest run: one M210, one facade fire on the tower's south face
# near the take-off zone, calm air, two minutes.
name: short_trial
arena: ../../../../scenarios/mbzirc2020_c3/arena.yaml
seed: 3
duration_s: 150
physics_rate_hz: 100
geo_origin: [24.4167, 54.4350, 5.0]
wind: {mean: [0.0, 0.0, 0.0], gust_stddev: 0.0}
variant: challenge3
fire_placement: fixed
fires:
  - {name: facade_south_0, kind: facade, floor: 0, position: [2.0, 0.6, 2.5], normal: [0, -1, 0], flame: true}
takeoff_zone: {min: [-5.0, -13.0, 0.0], max: [3.0, -11.0, 0.0]}
robots:
  - {name: m210_1, profile: ../../../../scenarios/mbzirc2020_c3/robots/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708}
