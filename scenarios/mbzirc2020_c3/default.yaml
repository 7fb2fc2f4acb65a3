# The default Challenge 3 trial: the full team of the reference system (an M600, two M210 and
# the SIAR UGV) in the arena, 15 minutes. Fires are not placed yet (a later step of the
# simulator issue).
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
