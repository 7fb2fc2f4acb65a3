# SIAR: 6-wheel skid-steer UGV, 0.7 m/s, 3 L tank, pan & tilt unit with thermal camera and hose.
platform: siar
kind: ugv
water_litres: 3.0
blankets: 0
lidar_offset: [0.0, 0.0, 0.7]
ugv:
  max_speed: 0.7
  radius_m: 0.55
# The pan & tilt unit aims the thermal camera and the hose together.
has_pan_tilt: true
pan_tilt:
  offset: [0.2, 0.0, 0.9]
  rate_deg_s: 60.0
thermal_cameras:
  - {name: front, mount: pan_tilt, offset: [0.05, 0.0, 0.08], roll_pitch_yaw_deg: [0.0, 0.0, 0.0]}
# It put out 1 L during a 60 s sweep: about 17 ml/s, with a 2 m jet.
pump:
  flow_ml_s: 17.0
  range_m: 2.0
  mount: pan_tilt
  nozzle_offset: [0.15, 0.0, -0.05]
  nozzle_roll_pitch_yaw_deg: [0.0, 0.0, 0.0]
# Hokuyo UTM-30LX for obstacle avoidance.
lidar2d:
  enabled: true
  offset: [0.4, 0.0, 0.35]
