# SIAR: 6-wheel skid-steer UGV, 0.7 m/s, 3 L tank, pan & tilt unit with thermal camera and hose.
platform: siar
kind: ugv
water_litres: 3.0
blankets: 0
lidar_offset: [0.0, 0.0, 0.7]
ugv:
  max_speed: 0.7
  radius_m: 0.55
