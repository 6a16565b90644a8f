# Golden tests of 'nav-map check' on the bundled maps (and the symmetric scenario map): the
# exact summary.
program: nav-map
cases:
  - name: concave-fig1
    args: [check, maps/concave-fig1.yaml]
    exit: 0
    stderr: ""
    stdout: |
      map 'concave-fig1' (maps/concave-fig1.yaml): ok
      table: 3000 x 2000 mm (4 border obstacles are added by nav-map build)
      obstacles: 1, 7 vertices, 2 reflex
        crown: polygon, 7 vertices, 2 reflex, area 360000 mm^2
      robot: wheel base 280 mm, wheel speed <= 400 mm/s, wheel accel <= 1000 mm/s^2, cycle 0.05 s
        shape default: 4 vertices, circumcircle radius 212.13 mm about the fulcrum
      goals: 3
        start: (400, 1000) 0 deg
        target: (2600, 1000) 0 deg
        notch: (1500, 1700) -90 deg
      symmetry: holds across x = 1500 mm: 0 mirrored pairs, 1 on the axis, one-sided: none
  - name: eurobot
    args: [check, maps/eurobot.yaml]
    exit: 0
    stderr: ""
    stdout: |
      map 'eurobot' (maps/eurobot.yaml): ok
      table: 3000 x 2000 mm (4 border obstacles are added by nav-map build)
      obstacles: 14, 116 vertices, 2 reflex
        stage: polygon, 8 vertices, 2 reflex, area 225000 mm^2
        ramp_left: polygon, 4 vertices, 0 reflex, area 45000 mm^2
        ramp_right: polygon, 4 vertices, 0 reflex, area 45000 mm^2
        depot_left: polygon, 4 vertices, 0 reflex, area 36000 mm^2
        depot_right: polygon, 4 vertices, 0 reflex, area 36000 mm^2
        wall_middle: polygon, 4 vertices, 0 reflex, area 30000 mm^2
        crate_a: polygon, 4 vertices, 0 reflex, area 26100 mm^2
        crate_b: polygon, 4 vertices, 0 reflex, area 26100 mm^2
        dock_corner: polygon, 3 vertices, 0 reflex, area 45000 mm^2
        ledge: polygon, 4 vertices, 0 reflex, area 24000 mm^2
        pillar_a: circle r=60 mm at (1100, 1100) as a 18-gon, area 11426 mm^2
        pillar_b: circle r=60 mm at (1900, 1100) as a 18-gon, area 11426 mm^2
        totem: circle r=125 mm at (1500, 900) as a 25-gon, area 49347 mm^2
        buoy: circle r=40 mm at (450, 1500) as a 12-gon, area 5145 mm^2
      robot: wheel base 260 mm, wheel speed <= 800 mm/s, wheel accel <= 1500 mm/s^2, cycle 0.02 s
        shape default: 4 vertices, circumcircle radius 197.99 mm about the fulcrum
        shape arm_open: 8 vertices, circumcircle radius 253.18 mm about the fulcrum
      goals: 5
        start: (400, 500) 0 deg
        target: (2600, 500) 180 deg
        stage_front: (1500, 1250) 90 deg
        far_left: (450, 1775) 0 deg
        far_right: (2550, 1750) 0 deg
      symmetry: holds across x = 1500 mm: 3 mirrored pairs, 3 on the axis, one-sided: crate_a, crate_b, dock_corner, ledge, buoy
  - name: paper-fig5
    args: [check, maps/paper-fig5.yaml]
    exit: 0
    stderr: ""
    stdout: |
      map 'paper-fig5' (maps/paper-fig5.yaml): ok
      table: 3000 x 2000 mm (4 border obstacles are added by nav-map build)
      obstacles: 4, 16 vertices, 0 reflex
        block_a: polygon, 4 vertices, 0 reflex, area 180000 mm^2
        block_b: polygon, 4 vertices, 0 reflex, area 150000 mm^2
        block_c: polygon, 4 vertices, 0 reflex, area 180000 mm^2
        block_d: polygon, 4 vertices, 0 reflex, area 150000 mm^2
      robot: wheel base 280 mm, wheel speed <= 400 mm/s, wheel accel <= 1000 mm/s^2, cycle 0.05 s
        shape default: 4 vertices, circumcircle radius 212.13 mm about the fulcrum
      goals: 3
        start: (250, 250) 0 deg
        target: (2700, 1700) 90 deg
        middle: (1150, 1100) 0 deg
  - name: u-trap
    args: [check, maps/u-trap.yaml]
    exit: 0
    stderr: ""
    stdout: |
      map 'u-trap' (maps/u-trap.yaml): ok
      table: 3000 x 2000 mm (4 border obstacles are added by nav-map build)
      obstacles: 1, 8 vertices, 2 reflex
        trap: polygon, 8 vertices, 2 reflex, area 315000 mm^2
      robot: wheel base 280 mm, wheel speed <= 400 mm/s, wheel accel <= 1000 mm/s^2, cycle 0.05 s
        shape default: 4 vertices, circumcircle radius 212.13 mm about the fulcrum
      goals: 3
        start: (500, 1000) 0 deg
        target: (2600, 1000) 0 deg
        pocket: (1500, 1000) 0 deg
      symmetry: holds across y = 1000 mm: 0 mirrored pairs, 1 on the axis, one-sided: none
  - name: symmetric
    args: [check, tests/scenarios/maps/symmetric.yaml]
    exit: 0
    stderr: ""
    stdout: |
      map 'symmetric' (tests/scenarios/maps/symmetric.yaml): ok
      table: 3000 x 2000 mm (4 border obstacles are added by nav-map build)
      obstacles: 14, 88 vertices, 2 reflex
        stage: polygon, 8 vertices, 2 reflex, area 100800 mm^2
        centre_block: polygon, 4 vertices, 0 reflex, area 80000 mm^2
        depot_a: polygon, 4 vertices, 0 reflex, area 36000 mm^2
        depot_b: polygon, 4 vertices, 0 reflex, area 36000 mm^2
        block_a: polygon, 4 vertices, 0 reflex, area 50000 mm^2
        block_b: polygon, 4 vertices, 0 reflex, area 50000 mm^2
        crate_a: polygon, 4 vertices, 0 reflex, area 26100 mm^2
        crate_b: polygon, 4 vertices, 0 reflex, area 26100 mm^2
        pillar_a: circle r=60 mm at (1000, 1250) as a 18-gon, area 11426 mm^2
        pillar_b: circle r=60 mm at (2000, 1250) as a 18-gon, area 11426 mm^2
        vault_a_side: polygon, 4 vertices, 0 reflex, area 14400 mm^2
        vault_a_top: polygon, 4 vertices, 0 reflex, area 13500 mm^2
        vault_b_side: polygon, 4 vertices, 0 reflex, area 14400 mm^2
        vault_b_top: polygon, 4 vertices, 0 reflex, area 13500 mm^2
      robot: wheel base 260 mm, wheel speed <= 800 mm/s, wheel accel <= 1500 mm/s^2, cycle 0.02 s
        shape default: 4 vertices, circumcircle radius 197.99 mm about the fulcrum
        shape arm_open: 8 vertices, circumcircle radius 253.18 mm about the fulcrum
      goals: 9
        start_a: (400, 1000) 0 deg
        start_b: (2600, 1000) 180 deg
        corner_a: (400, 1650) 90 deg
        corner_b: (2600, 1650) 90 deg
        block_a_face: (1005, 600) 180 deg
        block_b_face: (1995, 600) 0 deg
        centre_front: (1500, 500) -90 deg
        vault_a: (225, 225) 0 deg
        vault_b: (2775, 225) 180 deg
      symmetry: holds across x = 1500 mm: 6 mirrored pairs, 2 on the axis, one-sided: none
