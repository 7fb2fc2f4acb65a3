# Trial 1 of the paper (Section 7.1), no resets: the M600 (outdoor fire with the blanket, then the
# tower's west facade with water) and SIAR (the ground floor's indoor fire). The fires its robots
# went for stand at the sites their missions visit; the other five elsewhere.
# Ceiling (every attack the missions make perfect): outdoor by UAV 10 + first-floor facade 8 +
# ground-floor indoor by UGV 10 = 28 of 100. The paper scored 5.
name: mbzirc2020_c3_trial1
arena: arena.yaml
seed: 1
duration_s: 900
physics_rate_hz: 100
geo_origin: [24.4167, 54.4350, 5.0]
wind:
  mean: [2.0, 1.0, 0.0]
  gust_stddev: 1.5
  gust_time_constant_s: 3.0
variant: challenge3
fire_placement: fixed
fire_targets:
  water_opening_m: 0.3
  outdoor_disc_m: 1.0
  blanket_m: 1.5
takeoff_zone:
  min: [-5.0, -13.0, 0.0]
  max: [3.0, -11.0, 0.0]
clutter:
  - {name: parked_vehicle, min: [12.0, -12.0, 0.0], max: [16.5, -10.2, 1.5], material: steel, in_prior_map: false}
random_clutter:
  count: 5
  region_min: [12.0, -8.0, 0.0]
  region_max: [26.0, 18.0, 0.0]
  material: concrete
fires:
  - {name: outdoor_west, kind: outdoor, floor: 0, position: [-14.0, -8.0, 0.0], normal: [0, 0, 1]}
  - {name: facade_west_1, kind: facade, floor: 1, position: [-0.2, 3.0, 7.5], normal: [-1, 0, 0], flame: true}
  - {name: indoor_0, kind: indoor, floor: 0, position: [-3.0, 10.4, 1.0], normal: [0, -1, 0]}
  - {name: outdoor_east, kind: outdoor, floor: 0, position: [18.0, 5.0, 0.0], normal: [0, 0, 1]}
  - {name: facade_east_0, kind: facade, floor: 0, position: [10.6, 8.0, 2.5], normal: [1, 0, 0], flame: true}
  - {name: facade_north_2, kind: facade, floor: 2, position: [4.0, 10.6, 12.5], normal: [0, 1, 0], flame: true}
  - {name: indoor_1, kind: indoor, floor: 1, position: [10.4, 8.0, 6.2], normal: [-1, 0, 0]}
  - {name: indoor_2, kind: indoor, floor: 2, position: [10.4, 2.0, 11.0], normal: [-1, 0, 0]}
robots:
  - name: m600
    profile: robots/m600.yaml
    start: [-4.0, -12.0, 0.0]
    yaw: 1.5708
    gps_faults:
      # The paper's GPS near the building: a drift of 0.033 m/s for 450 s (15 m), then a 15 m jump.
      - {kind: drift, start_s: 60, end_s: 510, velocity: [0.033, 0.0, 0.0]}
      - {kind: jump, start_s: 510, end_s: 600, offset: [15.0, 0.0, 0.0]}
  - name: siar
    profile: robots/siar.yaml
    start: [-7.2, -8.0, 0.0]
    yaw: 1.5708
