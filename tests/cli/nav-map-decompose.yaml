# Golden tests of 'nav-map decompose' and of 'nav-map build' argument errors.
program: nav-map
cases:
  - name: fig1_json_three_pieces
    args: [decompose, maps/concave-fig1.yaml, --json]
    exit: 0
    stderr: ""
    stdout: |
      {"map":"concave-fig1","method":"keil-snoeyink","obstacles":[{"name":"crown","pieces":[[[1700.0,1000.0],[1900.0,700.0],[1900.0,1300.0]],[[1700.0,1000.0],[1500.0,1300.0],[1300.0,1000.0],[1100.0,700.0],[1900.0,700.0]],[[1300.0,1000.0],[1100.0,1300.0],[1100.0,700.0]]]}]}
  - name: utrap_text
    args: [decompose, maps/u-trap.yaml]
    exit: 0
    stdout: |
      trap: 8 vertices, 2 reflex -> 3 pieces
  - name: eurobot_text
    args: [decompose, maps/eurobot.yaml]
    exit: 0
    stdout: |
      stage: 8 vertices, 2 reflex -> 2 pieces
      ramp_left: 4 vertices, 0 reflex -> 1 piece
      ramp_right: 4 vertices, 0 reflex -> 1 piece
      depot_left: 4 vertices, 0 reflex -> 1 piece
      depot_right: 4 vertices, 0 reflex -> 1 piece
      wall_middle: 4 vertices, 0 reflex -> 1 piece
      crate_a: 4 vertices, 0 reflex -> 1 piece
      crate_b: 4 vertices, 0 reflex -> 1 piece
      dock_corner: 3 vertices, 0 reflex -> 1 piece
      ledge: 4 vertices, 0 reflex -> 1 piece
      pillar_a: 18 vertices, 0 reflex -> 1 piece
      pillar_b: 18 vertices, 0 reflex -> 1 piece
      totem: 25 vertices, 0 reflex -> 1 piece
      buoy: 12 vertices, 0 reflex -> 1 piece
  - name: unknown_method
    args: [decompose, maps/u-trap.yaml, --decomposition, foo]
    exit: 2
    stderr_contains: "--decomposition: foo not in {keil-snoeyink,cgal-optimal,hertel-mehlhorn}"
  - name: bad_map
    args: [decompose, tests/fixtures/bad/self-intersecting.yaml]
    exit: 2
    stderr: |
      tests/fixtures/bad/self-intersecting.yaml:12:27: error: obstacle 'rock' polygon is self-intersecting: edge 1-2 meets edge 3-4 (vertices are numbered from 1); expected a simple polygon
  - name: build_needs_output
    args: [build, maps/u-trap.yaml]
    exit: 2
    stderr_contains: "--output is required"
  - name: build_negative_overshoot
    args: [build, maps/u-trap.yaml, -o, build/never, --max-overshoot-mm, "-1"]
    exit: 2
    stderr_contains: "--max-overshoot-mm"
  - name: build_bad_map
    args: [build, tests/fixtures/bad/empty.yaml, -o, build/never]
    exit: 2
    stderr: |
      tests/fixtures/bad/empty.yaml:1:1: error: the map file is empty: expected a mapping that starts with 'format: tablenav-map/1'
