# What the m600's software knows about itself (the robot reads this, never the simulator's profile).
# Mountings are on base_link (x forward, y left, z up); roll/pitch/yaw in degrees, Z-Y-X.
platform: m600
kind: uav
lidar:
  offset: [0.0, 0.0, 0.35]
  roll_pitch_yaw_deg: [0.0, 0.0, 0.0]
imu:
  offset: [0.0, 0.0, 0.0]
  roll_pitch_yaw_deg: [0.0, 0.0, 0.0]
# The downward range finder, 5 cm above base_link.
altimeter:
  offset: [0.0, 0.0, 0.05]
odometry_source: loam
# LOAM: A-LOAM's parameters are the defaults (brigade::odometry::OdometryParams); override here.
odometry:
  deskew: true
odometry_compute: {mean_ms: 25.0, jitter_ms: 5.0, min_ms: 10.0}
# GoToGoal's local planner (docs/planning.md): the rolling 12 x 12 x 6 m grid at 0.2 m of the prior
# map and the latest three OS1 sweeps, re-planned at every sweep (10 Hz; --fast: 2 Hz) towards the
# point 5 m along the global path, with the global planner's margin.
navigation:
  # Obstacles grow by this on the prior map and in the local grid. The M600 is 0.85 m in radius and
  # the simulator counts contact within 0.9 of it along each axis (0.77 m off a face, 1.08 m off a
  # corner); a path keeps about the inflation less a cell diagonal off faces, so 0.8 was no margin,
  # 1.2 left a gust nothing at the annex roof's corner (grand seeds 2 and 10), and 1.4 put the
  # tracker 1.06 m from tower_south's corner on the way round it (default.yaml seed 9).
  inflation_m: 1.6
  # The collision body's centre above base_link (the body's radius above the landing gear): the
  # planners lower obstacles by it, so the inflation is the body's margin, not the gear's.
  body_centre_m: 0.85
  local_planner:
    rate_hz: 10.0
    planner: {size_m: [12.0, 12.0, 6.0], resolution_m: 0.2, lookahead_m: 5.0, inflation_m: 1.6, scans_kept: 3}
    compute: {mean_ms: 30.0, jitter_ms: 8.0, min_ms: 10.0}
# Fire perception and extinguishing (robot::FireOnboardConfig): the cameras as calibrated, the
# nozzle as mounted and the jet as measured on the bench (a 45-degree throw lands 3 m away).
fire:
  cameras:
    - {name: front, mount: front, width: 320, height: 240, hfov_deg: 32.0,
       extrinsics: {offset: [0.35, 0.0, -0.05], roll_pitch_yaw_deg: [0.0, 10.0, 0.0]}}
    - {name: nadir, mount: nadir, width: 320, height: 240, hfov_deg: 32.0,
       extrinsics: {offset: [0.1, 0.0, -0.2], roll_pitch_yaw_deg: [0.0, 90.0, 0.0]}}
  nozzle:
    mount: body
    pose: {offset: [0.5, 0.0, -0.1], roll_pitch_yaw_deg: [0.0, -5.0, 0.0]}
    jet: {exit_speed_m_s: 8.73, drag_time_s: 0.6, spread_deg: 1.5, target_opening_m: 0.3}
  # The blanket's gripper hangs the sheet 0.3 m aft of the body's centre, as mounted; drop tests
  # from 2 m put the sheet 0.2 s x the mean wind downwind of the release point.
  blanket:
    gripper_offset: [-0.3, 0.0, -0.4]
    wind_drift_s: 0.2
# The facade water attack (tasks::UavServoParams). The M600's body is 0.85 m in radius, 0.25 m
# more than the M210's: it keeps the missions' 2.5 m attack distance (at 2.0 m, as the M210
# attacks, the default trial's M600 attacks held M210s leaving the tower's windows beside it,
# seeds 11, 12 and 19).
facade_attack:
  attack_distance_m: 2.5
