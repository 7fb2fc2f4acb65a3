# What the siar's software knows about itself (the robot reads this, never the simulator's profile).
# Mountings are on base_link (x forward, y left, z up); roll/pitch/yaw in degrees, Z-Y-X.
platform: siar
kind: ugv
lidar:
  offset: [0.0, 0.0, 0.7]
  roll_pitch_yaw_deg: [0.0, 0.0, 0.0]
imu:
  offset: [0.0, 0.0, 0.0]
  roll_pitch_yaw_deg: [0.0, 0.0, 0.0]
odometry_source: loam
# LOAM: A-LOAM's parameters are the defaults (brigade::odometry::OdometryParams); override here.
odometry:
  deskew: true
  # Indoors the two faces of a 0.2 m wall lie within A-LOAM's 0.2 m plane test of each other, and
  # a plane fitted across both pulls the estimate through doorways (drift 0.53 % -> 0.32 % on the
  # mapping drive); outdoors (the UAVs) the far returns need the looser test.
  mapping: {plane_residual_m: 0.08}
odometry_compute: {mean_ms: 25.0, jitter_ms: 5.0, min_ms: 10.0}
# Planning on the floor slice at the map's 0.2 m: the 1.4 m doors leave 0.4 m of free centre
# line at 0.45 m of inflation (SIAR is 0.55 m in radius); the paper's UGV planner values (LoS
# 1.5 m, C_w 0.15) with the obstacle cost from SIAR's radius keep the path off the jambs.
navigation:
  resolution_m: 0.2
  inflation_m: 0.45
  planner: {search: {cost_weight: 0.15, max_los_m: 1.5, cost_radius_m: 0.55}}
  # GoToGoal's local planner: one layer from the Hokuyo's planar scans (obstacles 0.1-1.2 m above
  # the base) and the prior map's floor band, 8 x 8 m at 0.1 m, re-planned at every scan (10 Hz).
  # Off for now: with it SIAR met annex_inner's door jamb (trial1 seed 1, 47 s; the planar window's
  # path through the 1.4 m door, tracked by pure pursuit); the global path alone passes it.
  local_planner:
    enabled: false
    rate_hz: 10.0
    planner: {size_m: [8.0, 8.0, 0.2], resolution_m: 0.1, lookahead_m: 3.0, inflation_m: 0.45, scans_kept: 2,
              search: {cost_weight: 0.15, max_los_m: 1.5, cost_radius_m: 0.55}}
    compute: {mean_ms: 20.0, jitter_ms: 5.0, min_ms: 8.0}
    scan_offset_m: [0.4, 0.0, 0.35]
# Fire perception and extinguishing (robot::FireOnboardConfig): the camera and the hose both sit
# on the pan & tilt unit; the jet as measured on the bench (a 45-degree throw lands 2 m away).
fire:
  cameras:
    - {name: front, mount: pan_tilt, width: 320, height: 240, hfov_deg: 32.0,
       extrinsics: {offset: [0.05, 0.0, 0.08], roll_pitch_yaw_deg: [0.0, 0.0, 0.0]}}
  pan_tilt: {present: true, offset: [0.2, 0.0, 0.9], tilt_min_deg: -30.0, tilt_max_deg: 60.0}
  nozzle:
    mount: pan_tilt
    pose: {offset: [0.15, 0.0, -0.05], roll_pitch_yaw_deg: [0.0, 0.0, 0.0]}
    jet: {exit_speed_m_s: 6.50, drag_time_s: 0.6, spread_deg: 1.5, target_opening_m: 0.3}
  # SIAR confirms from where it stands (an inspection point): no viewpoint baseline.
  perception:
    tracker: {min_baseline_m: 0.0}
