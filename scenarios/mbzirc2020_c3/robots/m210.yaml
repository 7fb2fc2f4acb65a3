# DJI M210: 1 L of water; Ouster OS1-16; front thermal camera.
platform: m210
kind: uav
water_litres: 1.0
blankets: 0
lidar_offset: [0.0, 0.0, 0.3]
uav:
  max_horizontal_speed: 5.0
  radius_m: 0.6
thermal_cameras:
  - {name: front, mount: body, offset: [0.3, 0.0, -0.05], roll_pitch_yaw_deg: [0.0, 10.0, 0.0]}
pump:
  flow_ml_s: 50.0
  range_m: 3.0
  nozzle_offset: [0.45, 0.0, -0.1]
  nozzle_roll_pitch_yaw_deg: [0.0, -5.0, 0.0]
