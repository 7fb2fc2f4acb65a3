# DJI M210: 1 L of water; Ouster OS1-16; front thermal camera.
platform: m210
kind: uav
water_litres: 1.0
blankets: 0
lidar_offset: [0.0, 0.0, 0.3]
uav:
  max_horizontal_speed: 5.0
  radius_m: 0.6
