# Fire bench (gusty): one fire per attack kind (a ground-floor facade fire for a UAV, the annex's
# indoor fire for SIAR, a first-floor indoor fire a UAV reaches through the tower's 2 m window,
# an outdoor fire for the M600's blanket), the hot things that are not fires of default.yaml,
# and SIAR's hose misaligned by 4 deg of pan and 2 deg of tilt against its camera (the cause of
# the paper's 350 ml). `brigade bench fire --scenario` this file.
name: mbzirc2020_c3_fire_gusty
arena: ../arena.yaml
seed: 1
duration_s: 900
physics_rate_hz: 100
geo_origin: [24.4167, 54.4350, 5.0]
# Gusts of 2.7 m/s standard deviation (about 8 m/s peaks) on a 2 m/s mean, as in the paper's
# windy trial (it put 8 ml on a facade fire).
wind:
  mean: [2.0, 1.0, 0.0]
  gust_stddev: 2.7
  gust_time_constant_s: 3.0
variant: challenge3
fire_placement: fixed
fire_targets:
  water_opening_m: 0.3
  outdoor_disc_m: 1.0
  blanket_m: 1.5
fires:
  - {name: facade_0, kind: facade, floor: 0, position: [2.0, 0.6, 2.5], normal: [0, -1, 0], flame: true}
  - {name: indoor_0, kind: indoor, floor: 0, position: [-10.2, 3.0, 1.0], normal: [1, 0, 0]}
  - {name: indoor_1, kind: indoor, floor: 1, position: [8.0, 10.4, 6.2], normal: [0, -1, 0]}
  - {name: outdoor_0, kind: outdoor, floor: 0, position: [6.0, -8.0, 0.0], normal: [0, 0, 1]}
takeoff_zone:
  min: [-5.0, -13.0, 0.0]
  max: [3.0, -11.0, 0.0]
clutter:
  - {name: parked_vehicle, min: [12.0, -12.0, 0.0], max: [16.5, -10.2, 1.5], material: steel, in_prior_map: false}
robots:
  - name: m600
    profile: ../robots/m600.yaml
    start: [-4.0, -12.0, 0.0]
    yaw: 1.5708
  - name: m210_1
    profile: ../robots/m210.yaml
    start: [-1.0, -12.0, 0.0]
    yaw: 1.5708
  - name: m210_2
    profile: ../robots/m210.yaml
    start: [2.0, -12.0, 0.0]
    yaw: 1.5708
  - name: siar
    profile: ../robots/siar.yaml
    start: [-7.2, -8.0, 0.0]
    yaw: 1.5708
mounting_errors:
  - {robot: siar, nozzle: {pan_deg: 4.0, tilt_deg: 2.0}}
sun: {azimuth_deg: 135.0, elevation_deg: 45.0}
hot_objects:
  - {name: vehicle_roof, kind: hot_plate, position: [14.25, -11.1, 1.51], normal: [0, 0, 1], width_m: 4.0, height_m: 1.6, celsius: 80.0}
  - {name: metal_sheet, kind: hot_plate, position: [-20.0, -2.0, 0.02], normal: [0, 0, 1], width_m: 2.0, height_m: 1.2, celsius: 82.0}
  - {name: generator_glint, kind: glint, position: [15.0, -5.5, 1.41], normal: [0, 0, 1], width_m: 1.8, height_m: 0.8, celsius: 180.0, glint_half_angle_deg: 4.0}
  - {name: vehicle_roof_glint, kind: glint, position: [14.25, -11.1, 1.51], normal: [0, 0, 1], width_m: 4.0, height_m: 1.6, curvature_radius_m: 2.5, radius_m: 0.08, celsius: 200.0}
  - {name: ac_unit_glint, kind: glint, position: [-7.25, 7.75, 4.31], normal: [0, 0, 1], width_m: 1.3, height_m: 1.3, celsius: 160.0, glint_half_angle_deg: 4.0}
  - {name: generator_exhaust, kind: exhaust, position: [16.15, -5.5, 1.2], radius_m: 0.06, celsius: 300.0}
  - {name: vehicle_exhaust, kind: exhaust, position: [8.0, -15.5, 0.4], path_to: [24.0, -15.5, 0.4], speed_m_s: 0.5, radius_m: 0.06, celsius: 350.0}
