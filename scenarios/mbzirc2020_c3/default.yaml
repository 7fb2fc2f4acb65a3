# The default Challenge 3 trial: the full team of the reference system (an M600, two M210 and
# the SIAR UGV) in the arena, 15 minutes, fires drawn from the seed among the arena's fire sites,
# and clutter the prior map does not have (a parked vehicle and boxes).
name: mbzirc2020_c3_default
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
fire_placement: drawn
fire_targets:
  water_opening_m: 0.3
  outdoor_disc_m: 1.0
  blanket_m: 1.5
# A minute in which the station hears nothing and is not heard (its antenna's cable, say): the
# robots carry on, and with the team state stale each UAV keeps to its sector and altitude band.
comm_outages:
  - {start_s: 150, duration_s: 60, host: station}
# A narrow take-off zone shared by the UAVs (each lands back on its own start).
takeoff_zone:
  min: [-5.0, -13.0, 0.0]
  max: [3.0, -11.0, 0.0]
clutter:
  - {name: parked_vehicle, min: [12.0, -12.0, 0.0], max: [16.5, -10.2, 1.5], material: steel, in_prior_map: false}
random_clutter:
  count: 5
  # East of the tower, off the UGV's way to the entrance.
  region_min: [12.0, -8.0, 0.0]
  region_max: [26.0, 18.0, 0.0]
  material: concrete
robots:
  - name: m600
    profile: robots/m600.yaml
    start: [-4.0, -12.0, 0.0]
    yaw: 1.5708
  - name: m210_1
    profile: robots/m210.yaml
    start: [-1.0, -12.0, 0.0]
    yaw: 1.5708
    gps_faults:
      # What the paper saw near the building: minutes of drift, then a 15 m jump.
      - {kind: drift, start_s: 120, end_s: 300, velocity: [0.05, -0.03, 0.0]}
      - {kind: jump, start_s: 400, end_s: 460, offset: [15.0, 0.0, 0.0]}
  - name: m210_2
    profile: robots/m210.yaml
    start: [2.0, -12.0, 0.0]
    yaw: 1.5708
  - name: siar
    profile: robots/siar.yaml
    start: [-7.2, -8.0, 0.0]
    yaw: 1.5708
# Hot things that are not fires (thermal cameras only: not scored, not in the prior map): the
# parked vehicle's sun-heated roof and a glint that moves over it as the viewer moves (a curved
# roof), a metal sheet, glints on the generator's and the annex AC unit's tops (bright only near
# the sun's mirror direction), the generator's exhaust and a service vehicle's exhaust driving
# slowly along the south side of the field. docs/sim.md describes them.
sun: {azimuth_deg: 135.0, elevation_deg: 45.0}
hot_objects:
  - {name: vehicle_roof, kind: hot_plate, position: [14.25, -11.1, 1.51], normal: [0, 0, 1], width_m: 4.0, height_m: 1.6, celsius: 80.0}
  - {name: metal_sheet, kind: hot_plate, position: [-20.0, -2.0, 0.02], normal: [0, 0, 1], width_m: 2.0, height_m: 1.2, celsius: 82.0}
  - {name: generator_glint, kind: glint, position: [15.0, -5.5, 1.41], normal: [0, 0, 1], width_m: 1.8, height_m: 0.8, celsius: 180.0, glint_half_angle_deg: 4.0}
  - {name: vehicle_roof_glint, kind: glint, position: [14.25, -11.1, 1.51], normal: [0, 0, 1], width_m: 4.0, height_m: 1.6, curvature_radius_m: 2.5, radius_m: 0.08, celsius: 200.0}
  - {name: ac_unit_glint, kind: glint, position: [-7.25, 7.75, 4.31], normal: [0, 0, 1], width_m: 1.3, height_m: 1.3, celsius: 160.0, glint_half_angle_deg: 4.0}
  - {name: generator_exhaust, kind: exhaust, position: [16.15, -5.5, 1.2], radius_m: 0.06, celsius: 300.0}
  - {name: vehicle_exhaust, kind: exhaust, position: [8.0, -15.5, 0.4], path_to: [24.0, -15.5, 0.4], speed_m_s: 0.5, radius_m: 0.06, celsius: 350.0}
