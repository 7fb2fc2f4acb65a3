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
