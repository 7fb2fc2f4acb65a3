# What the team knows before the default trial: the map frame's datum and, per robot, its
# onboard configuration and surveyed start pose (robots read this, never default.yaml).
datum: [24.4167, 54.4350, 5.0]
robots:
  - {name: m600, onboard: onboard/m600.yaml, start: [-4.0, -12.0, 0.0], yaw: 1.5708}
  - {name: m210_1, onboard: onboard/m210.yaml, start: [-1.0, -12.0, 0.0], yaw: 1.5708}
  - {name: m210_2, onboard: onboard/m210.yaml, start: [2.0, -12.0, 0.0], yaw: 1.5708}
  - {name: siar, onboard: onboard/siar.yaml, start: [-7.2, -8.0, 0.0], yaw: 1.5708}
