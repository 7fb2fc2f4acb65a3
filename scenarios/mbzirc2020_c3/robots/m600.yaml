# DJI M600: 1 L of water and one fire blanket; Ouster OS1-16; nadir and front thermal cameras.
platform: m600
kind: uav
water_litres: 1.0
blankets: 1
lidar_offset: [0.0, 0.0, 0.35]
uav:
  max_horizontal_speed: 5.0
  radius_m: 0.85
