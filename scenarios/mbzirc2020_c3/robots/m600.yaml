# DJI M600: 1 L of water and one fire blanket; Ouster OS1-16; nadir and front thermal cameras.
platform: m600
kind: uav
water_litres: 1.0
blankets: 1
lidar_offset: [0.0, 0.0, 0.35]
uav:
  max_horizontal_speed: 5.0
  radius_m: 0.85
thermal_cameras:
  - {name: front, mount: body, offset: [0.35, 0.0, -0.05], roll_pitch_yaw_deg: [0.0, 10.0, 0.0]}
  - {name: nadir, mount: body, offset: [0.1, 0.0, -0.2], roll_pitch_yaw_deg: [0.0, 90.0, 0.0]}
# The paper's pumps: 300 L/h open flow; with the restrictor 1 L goes in about 20 s.
pump:
  flow_ml_s: 50.0
  range_m: 3.0
  nozzle_offset: [0.5, 0.0, -0.1]
  nozzle_roll_pitch_yaw_deg: [0.0, -5.0, 0.0]
blanket:
  offset: [-0.3, 0.0, -0.4]
