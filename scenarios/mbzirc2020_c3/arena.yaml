# The MBZIRC 2020 Challenge 3 arena, modelled on the reference team's map
# (../shared/data/maps/mbzirc_challenge3.bt: same frame and footprint) and the winning team's
# Gazebo world (tower about 18 m, floors every 5 m). Coordinates in metres, ENU, z up.
#
# Building: a three-floor tower (x -0.2..10.6, y 0.6..10.6; slabs at 5 m and 9.8 m, roof at 15 m,
# a stair house to 18 m) and a one-floor annex to its west (x -10.4..-0.2, roof at 3.3 m) with the
# entrance the UGV drives through. Four corner scaffolds and two low boxes stand in the field.
name: mbzirc2020_c3
bounds_min: [-32.0, -22.0, -0.2]
bounds_max: [37.0, 27.0, 22.0]
ground_z: 0.0
ground_material: asphalt

materials:
  - {name: asphalt, celsius: 42.0, emissivity: 0.95}
  - {name: concrete, celsius: 34.0, emissivity: 0.92}
  - {name: steel, celsius: 38.0, emissivity: 0.30}
  # Sun-heated surfaces a naive threshold would take for fire (50-70 deg C).
  - {name: sunlit_metal, celsius: 64.0, emissivity: 0.90}
  - {name: sunlit_panel, celsius: 56.0, emissivity: 0.95}

boxes:
  # Slabs and roofs
  - {name: annex_roof, min: [-10.4, 0.6, 3.1], max: [-0.2, 10.6, 3.3]}
  - {name: tower_slab_1, min: [-0.2, 0.6, 5.0], max: [10.6, 10.6, 5.2]}
  - {name: tower_slab_2, min: [-0.2, 0.6, 9.8], max: [10.6, 10.6, 10.0]}
  - {name: tower_roof, min: [-0.2, 0.6, 15.0], max: [10.6, 10.6, 15.2]}
  - {name: stair_house, min: [3.4, 3.6, 15.2], max: [5.8, 6.6, 18.0]}
  # Distractors
  - {name: annex_ac_unit, min: [-8.0, 7.0, 3.3], max: [-6.5, 8.5, 4.3], material: sunlit_metal}
  - {name: generator, min: [14.0, -6.0, 0.0], max: [16.0, -5.0, 1.4], material: sunlit_panel}
  # Field
  - {name: scaffold_nw, min: [-32.0, 17.6, 0.0], max: [-23.6, 26.6, 20.0], material: steel}
  - {name: scaffold_ne, min: [28.0, 17.6, 0.0], max: [36.4, 26.6, 20.0], material: steel}
  - {name: scaffold_sw, min: [-32.0, -21.6, 0.0], max: [-23.6, -13.4, 20.0], material: steel}
  - {name: scaffold_se, min: [28.0, -21.6, 0.0], max: [36.4, -13.4, 20.0], material: steel}
  - {name: box_west, min: [-21.8, -21.4, 0.0], max: [-12.2, -16.4, 2.0], material: steel}
  - {name: box_east, min: [16.0, -21.4, 0.0], max: [26.8, -16.4, 2.0], material: steel}

walls:
  # Tower: windows on every floor; the large ones (2 x 2 m) let a UAV in.
  - name: tower_south
    from: [-0.1, 0.7]
    to: [10.5, 0.7]
    top: 15.2
    openings:
      - {name: window_g, at: 7.0, width: 1.2, bottom: 1.0, top: 2.2}
      - {name: uav_window_1, at: 4.0, width: 2.0, bottom: 6.0, top: 8.0}
      - {name: uav_window_2, at: 4.0, width: 2.0, bottom: 11.0, top: 13.0}
  - name: tower_east
    from: [10.5, 0.7]
    to: [10.5, 10.5]
    top: 15.2
    openings:
      - {name: window_g, at: 4.4, width: 1.2, bottom: 1.0, top: 2.2}
      - {name: window_1, at: 2.0, width: 1.2, bottom: 6.2, top: 7.4}
      - {name: window_2, at: 6.5, width: 1.2, bottom: 11.2, top: 12.4}
  - name: tower_north
    from: [10.5, 10.5]
    to: [-0.1, 10.5]
    top: 15.2
    openings:
      - {name: window_g, at: 3.0, width: 1.2, bottom: 1.0, top: 2.2}
      - {name: uav_window_1, at: 6.0, width: 2.0, bottom: 6.0, top: 8.0}
      - {name: window_2, at: 2.0, width: 1.2, bottom: 11.2, top: 12.4}
  - name: tower_west
    from: [-0.1, 10.5]
    to: [-0.1, 0.7]
    top: 15.2
    openings:
      - {name: door_annex, at: 5.0, width: 1.4, bottom: 0.0, top: 2.2}
      - {name: window_1, at: 4.0, width: 1.2, bottom: 6.2, top: 7.4}
      - {name: window_2, at: 4.0, width: 1.2, bottom: 11.2, top: 12.4}
  # Annex: the entrance (1.6 m) on the south side.
  - name: annex_south
    from: [-10.3, 0.7]
    to: [-0.1, 0.7]
    top: 3.1
    openings:
      - {name: entrance, at: 2.0, width: 1.6, bottom: 0.0, top: 2.4}
      - {name: window, at: 6.5, width: 1.2, bottom: 1.0, top: 2.2}
  - name: annex_west
    from: [-10.3, 0.7]
    to: [-10.3, 10.5]
    top: 3.1
    openings:
      - {name: window, at: 4.5, width: 1.2, bottom: 1.0, top: 2.2}
  - name: annex_north
    from: [-10.3, 10.5]
    to: [-0.1, 10.5]
    top: 3.1
    openings:
      - {name: window, at: 3.0, width: 1.2, bottom: 1.0, top: 2.2}
  # Ground-floor inner walls
  - name: annex_inner
    from: [-5.2, 0.7]
    to: [-5.2, 7.0]
    top: 3.1
    openings:
      - {name: door, at: 3.4, width: 1.4, bottom: 0.0, top: 2.2}
  - name: tower_inner_g
    from: [5.2, 10.5]
    to: [5.2, 4.0]
    top: 5.0
    openings:
      - {name: door, at: 2.0, width: 1.2, bottom: 0.0, top: 2.2}

ambient_celsius: 35.0
sky_celsius: -10.0

# Where the rules allow fires (a scenario draws one facade and one indoor fire per floor and two
# outdoor fires from these). Wall fires: the centre of the plate on the wall face, the normal out
# of the wall; plates stay clear of windows. Outdoor fires: discs on open ground.
fire_sites:
  # Facade, ground floor (plates at 2.5 m; the annex's west face too)
  - {kind: facade, floor: 0, position: [2.0, 0.6, 2.5], normal: [0, -1, 0], flame: true}
  - {kind: facade, floor: 0, position: [10.6, 8.0, 2.5], normal: [1, 0, 0], flame: true}
  - {kind: facade, floor: 0, position: [4.0, 10.6, 2.5], normal: [0, 1, 0], flame: true}
  - {kind: facade, floor: 0, position: [-10.4, 8.0, 2.0], normal: [-1, 0, 0], flame: true}
  # Facade, first floor
  - {kind: facade, floor: 1, position: [8.0, 0.6, 7.5], normal: [0, -1, 0], flame: true}
  - {kind: facade, floor: 1, position: [10.6, 7.0, 7.5], normal: [1, 0, 0], flame: true}
  - {kind: facade, floor: 1, position: [1.0, 10.6, 7.5], normal: [0, 1, 0], flame: true}
  - {kind: facade, floor: 1, position: [-0.2, 3.0, 7.5], normal: [-1, 0, 0], flame: true}
  # Facade, second floor
  - {kind: facade, floor: 2, position: [8.0, 0.6, 12.5], normal: [0, -1, 0], flame: true}
  - {kind: facade, floor: 2, position: [10.6, 3.0, 12.5], normal: [1, 0, 0], flame: true}
  - {kind: facade, floor: 2, position: [4.0, 10.6, 12.5], normal: [0, 1, 0], flame: true}
  - {kind: facade, floor: 2, position: [-0.2, 3.0, 12.5], normal: [-1, 0, 0], flame: true}
  # Indoor, ground floor (reachable by the UGV through the entrance)
  - {kind: indoor, floor: 0, position: [-3.0, 10.4, 1.0], normal: [0, -1, 0]}
  - {kind: indoor, floor: 0, position: [-10.2, 3.0, 1.0], normal: [1, 0, 0]}
  - {kind: indoor, floor: 0, position: [10.4, 3.0, 1.0], normal: [-1, 0, 0]}
  # Indoor, first floor (slab top at 5.2 m)
  - {kind: indoor, floor: 1, position: [10.4, 8.0, 6.2], normal: [-1, 0, 0]}
  - {kind: indoor, floor: 1, position: [8.0, 10.4, 6.2], normal: [0, -1, 0]}
  - {kind: indoor, floor: 1, position: [0.0, 2.0, 6.2], normal: [1, 0, 0]}
  # Indoor, second floor (slab top at 10 m)
  - {kind: indoor, floor: 2, position: [2.0, 10.4, 11.0], normal: [0, -1, 0]}
  - {kind: indoor, floor: 2, position: [10.4, 2.0, 11.0], normal: [-1, 0, 0]}
  - {kind: indoor, floor: 2, position: [9.0, 0.8, 11.0], normal: [0, 1, 0]}
  # Outdoor, on the ground
  - {kind: outdoor, floor: 0, position: [-15.0, -5.0, 0.0], normal: [0, 0, 1]}
  - {kind: outdoor, floor: 0, position: [18.0, 5.0, 0.0], normal: [0, 0, 1]}
  - {kind: outdoor, floor: 0, position: [6.0, -8.0, 0.0], normal: [0, 0, 1]}
  - {kind: outdoor, floor: 0, position: [-18.0, 10.0, 0.0], normal: [0, 0, 1]}
  - {kind: outdoor, floor: 0, position: [2.0, 20.0, 0.0], normal: [0, 0, 1]}
  - {kind: outdoor, floor: 0, position: [20.0, -10.0, 0.0], normal: [0, 0, 1]}
