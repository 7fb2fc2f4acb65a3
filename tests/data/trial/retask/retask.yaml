# The re-tasking trial (tests/retask_test.cpp): one facade fire on the tower's south face. The
# first M210 sweeps past it without a detection task of its own (its mission goes for no fire) and
# reports it unclaimed; the second, airborne on its own mission further east, is the only bidder
# with a tree for it, is awarded it by the station, attacks it and resumes its own mission.
name: retask_trial
arena: ../../../../scenarios/mbzirc2020_c3/arena.yaml
seed: 5
duration_s: 220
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
  - {name: m210_2, profile: ../../../../scenarios/mbzirc2020_c3/robots/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708}
