# A scenario whose robot has a profile that does not exist (brigade trial must refuse it).
name: unknown_profile
arena: ../../../scenarios/mbzirc2020_c3/arena.yaml
robots:
  - {name: m600, profile: ../../../scenarios/mbzirc2020_c3/robots/m700.yaml, start: [-4.0, -12.0, 0.0], yaw: 1.5708}
