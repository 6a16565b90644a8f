# Golden tests of 'nav-map check' on bad maps: every fixture in tests/fixtures/bad/ with the
# exact message and exit code expected. Run in-process by tests/cli/golden_test.cpp.
program: nav-map
cases:
  - name: circle-outside
    args: [check, tests/fixtures/bad/circle-outside.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/circle-outside.yaml:13:27: error: obstacle 'totem' reaches outside the table: the circle at (2950, 1000) with radius 125 mm is not within [0, 3000] x [0, 2000] mm
  - name: circle-two-sides
    args: [check, tests/fixtures/bad/circle-two-sides.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/circle-two-sides.yaml:13:73: error: obstacle 'totem' circle sides must be between 3 and 4096, got 2
  - name: collinear
    args: [check, tests/fixtures/bad/collinear.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/collinear.yaml:12:27: error: obstacle 'rock' polygon has zero area: all its 3 vertices lie on one line
  - name: duplicate-goal
    args: [check, tests/fixtures/bad/duplicate-goal.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/duplicate-goal.yaml:17:3: error: duplicate key 'start' in goals (first at line 15)
  - name: duplicate-key
    args: [check, tests/fixtures/bad/duplicate-key.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/duplicate-key.yaml:3:1: error: duplicate key 'name' in the map (first at line 2)
  - name: duplicate-obstacle
    args: [check, tests/fixtures/bad/duplicate-obstacle.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/duplicate-obstacle.yaml:13:5: error: duplicate obstacle name 'rock' (first at line 12)
  - name: empty
    args: [check, tests/fixtures/bad/empty.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/empty.yaml:1:1: error: the map file is empty: expected a mapping that starts with 'format: tablenav-map/1'
  - name: goal-in-obstacle
    args: [check, tests/fixtures/bad/goal-in-obstacle.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/goal-in-obstacle.yaml:15:10: error: goal 'start' at (1200, 750) is inside obstacle 'rock': expected a pose the robot's fulcrum can reach
  - name: goal-off-table
    args: [check, tests/fixtures/bad/goal-off-table.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/goal-off-table.yaml:15:10: error: goal 'start' at (3200, 250) is off the table [0, 3000] x [0, 2000] mm
  - name: goal-two-numbers
    args: [check, tests/fixtures/bad/goal-two-numbers.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/goal-two-numbers.yaml:15:10: error: goal 'start' must be a pose [x_mm, y_mm, theta_deg]
  - name: inf-accel
    args: [check, tests/fixtures/bad/inf-accel.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/inf-accel.yaml:7:26: error: robot.max_wheel_accel_mm_s2 must be a finite number, got 'inf'
  - name: missing-cycle
    args: [check, tests/fixtures/bad/missing-cycle.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/missing-cycle.yaml:4:1: error: robot is missing key 'cycle_s': expected the control period in seconds
  - name: missing-format
    args: [check, tests/fixtures/bad/missing-format.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/missing-format.yaml:1:1: error: the map is missing key 'format': expected 'format: tablenav-map/1'
  - name: missing-table
    args: [check, tests/fixtures/bad/missing-table.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/missing-table.yaml:1:1: error: the map is missing key 'table': expected table: {width_mm: W, height_mm: H}
  - name: nan-speed
    args: [check, tests/fixtures/bad/nan-speed.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/nan-speed.yaml:6:25: error: robot.max_wheel_speed_mm_s must be a finite number, got '.nan'
  - name: negative-cycle
    args: [check, tests/fixtures/bad/negative-cycle.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/negative-cycle.yaml:8:12: error: robot.cycle_s must be positive, got -0.05
  - name: negative-speed
    args: [check, tests/fixtures/bad/negative-speed.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/negative-speed.yaml:6:25: error: robot.max_wheel_speed_mm_s must be positive, got -400
  - name: no-default-shape
    args: [check, tests/fixtures/bad/no-default-shape.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/no-default-shape.yaml:9:3: error: robot.shapes has no 'default' shape: expected the shape the robot starts with
  - name: not-a-mapping
    args: [check, tests/fixtures/bad/not-a-mapping.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/not-a-mapping.yaml:1:1: error: a map file must be a YAML mapping that starts with 'format: tablenav-map/1'
  - name: not-yaml
    args: [check, tests/fixtures/bad/not-yaml.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/not-yaml.yaml:4:6: error: not valid YAML (end of map flow not found)
  - name: obstacle-outside
    args: [check, tests/fixtures/bad/obstacle-outside.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/obstacle-outside.yaml:12:27: error: obstacle 'rock' reaches outside the table: vertex (3100, 600) is not in [0, 3000] x [0, 2000] mm
  - name: only-comment
    args: [check, tests/fixtures/bad/only-comment.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/only-comment.yaml:1:1: error: the map file is empty: expected a mapping that starts with 'format: tablenav-map/1'
  - name: overflow-cycle
    args: [check, tests/fixtures/bad/overflow-cycle.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/overflow-cycle.yaml:8:12: error: robot.cycle_s is out of range: '1e999' does not fit a double
  - name: polygon-and-circle
    args: [check, tests/fixtures/bad/polygon-and-circle.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/polygon-and-circle.yaml:13:5: error: obstacle 'totem' must have exactly one of 'polygon' or 'circle'
  - name: repeated-vertex
    args: [check, tests/fixtures/bad/repeated-vertex.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/repeated-vertex.yaml:12:67: error: obstacle 'rock' polygon vertex 4 repeats vertex 1 (1000, 600): a simple polygon visits each point once
  - name: self-intersecting
    args: [check, tests/fixtures/bad/self-intersecting.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/self-intersecting.yaml:12:27: error: obstacle 'rock' polygon is self-intersecting: edge 1-2 meets edge 3-4 (vertices are numbered from 1); expected a simple polygon
  - name: shape-misses-fulcrum
    args: [check, tests/fixtures/bad/shape-misses-fulcrum.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/shape-misses-fulcrum.yaml:10:14: error: robot shape 'default' does not contain the fulcrum (0, 0): the robot frame's origin is the middle of the wheel axis and must lie inside the shape
  - name: shape-self-intersecting
    args: [check, tests/fixtures/bad/shape-self-intersecting.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/shape-self-intersecting.yaml:10:14: error: robot shape 'default' is self-intersecting: edge 1-2 meets edge 3-4 (vertices are numbered from 1); expected a simple polygon
  - name: two-vertices
    args: [check, tests/fixtures/bad/two-vertices.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/two-vertices.yaml:12:27: error: obstacle 'rock' polygon has 2 vertices: a polygon needs at least 3
  - name: unknown-key-robot
    args: [check, tests/fixtures/bad/unknown-key-robot.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/unknown-key-robot.yaml:9:3: error: unknown key 'wheel_radius_mm' in robot: expected one of wheel_base_mm, max_wheel_speed_mm_s, max_wheel_accel_mm_s2, cycle_s, shapes
  - name: unknown-key-top
    args: [check, tests/fixtures/bad/unknown-key-top.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/unknown-key-top.yaml:3:1: error: unknown key 'colour' in the map: expected one of format, name, table, robot, obstacles, goals, symmetry
  - name: wrong-format
    args: [check, tests/fixtures/bad/wrong-format.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/wrong-format.yaml:1:9: error: unsupported format 'tablenav-map/2': this tool reads 'tablenav-map/1'
  - name: wrong-type-polygon
    args: [check, tests/fixtures/bad/wrong-type-polygon.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/wrong-type-polygon.yaml:12:27: error: obstacle 'rock' polygon must be a list of points [[x_mm, y_mm], ...]
  - name: wrong-type-string
    args: [check, tests/fixtures/bad/wrong-type-string.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/wrong-type-string.yaml:5:18: error: robot.wheel_base_mm must be a number, got the string "280"
  - name: zero-accel
    args: [check, tests/fixtures/bad/zero-accel.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/zero-accel.yaml:7:26: error: robot.max_wheel_accel_mm_s2 must be positive, got 0
  - name: zero-area-sliver
    args: [check, tests/fixtures/bad/zero-area-sliver.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/zero-area-sliver.yaml:12:27: error: obstacle 'rock' polygon has an area of 0.0002 mm^2: expected at least 1 mm^2 (a degenerate sliver)
  - name: zero-radius
    args: [check, tests/fixtures/bad/zero-radius.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/zero-radius.yaml:13:61: error: obstacle 'totem' circle radius_mm must be positive, got 0
  - name: zero-wheel-base
    args: [check, tests/fixtures/bad/zero-wheel-base.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/zero-wheel-base.yaml:5:18: error: robot.wheel_base_mm must be positive, got 0
  - name: missing_file
    args: [check, tests/fixtures/does-not-exist.yaml]
    exit: 2
    stderr: |
      tests/fixtures/does-not-exist.yaml: error: cannot open: No such file or directory
  - name: no_subcommand
    args: []
    exit: 2
    stderr_contains: A subcommand is required
  - name: unknown_option
    args: [check, --frobnicate, maps/eurobot.yaml]
    exit: 2
    stderr_contains: frobnicate
  - name: help
    args: [--help]
    exit: 0
    stdout_contains: "Exit codes: 0 done, 1 failed, 2 bad input or usage."
  - name: symmetry-at-outside
    args: [check, tests/fixtures/bad/symmetry-at-outside.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-at-outside.yaml:18:28: error: symmetry.at_mm is 2000: the mirror line must cross the table, strictly between 0 and 2000 along y
  - name: symmetry-bad-axis
    args: [check, tests/fixtures/bad/symmetry-bad-axis.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-bad-axis.yaml:18:18: error: symmetry.axis must be one of x, y, got 'z'
  - name: symmetry-missing-at
    args: [check, tests/fixtures/bad/symmetry-missing-at.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-missing-at.yaml:18:1: error: symmetry is missing key 'at_mm': expected the mirror line's position in mm
  - name: symmetry-unknown-key
    args: [check, tests/fixtures/bad/symmetry-unknown-key.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-unknown-key.yaml:18:34: error: unknown key 'mirror_goals' in symmetry: expected one of axis, at_mm, one_sided
  - name: symmetry-unknown-one-sided
    args: [check, tests/fixtures/bad/symmetry-unknown-one-sided.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-unknown-one-sided.yaml:18:46: error: symmetry.one_sided names 'rock_c', which is not an obstacle of the map: expected obstacle names
  - name: symmetry-one-sided-twice
    args: [check, tests/fixtures/bad/symmetry-one-sided-twice.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-one-sided-twice.yaml:18:53: error: symmetry.one_sided lists 'totem' twice
  - name: symmetry-no-mirror
    args: [check, tests/fixtures/bad/symmetry-no-mirror.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-no-mirror.yaml:14:5: error: obstacle 'totem' has no mirror image across x = 1500 mm: expected a circle of radius 125 mm at (1800, 1500); if it stands on one side only, add 'totem' to symmetry.one_sided
  - name: symmetry-near-miss
    args: [check, tests/fixtures/bad/symmetry-near-miss.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-near-miss.yaml:12:5: error: obstacle 'rock_a' has no mirror image across x = 1500 mm: expected a polygon [[2000, 900], [1600, 900], [1600, 600], [2000, 600]]; the nearest, 'rock_b', is 0.60 mm off (at most 0.5 mm); if it stands on one side only, add 'rock_a' to symmetry.one_sided
  - name: symmetry-mirror-is-one-sided
    args: [check, tests/fixtures/bad/symmetry-mirror-is-one-sided.yaml]
    exit: 2
    stdout: ""
    stderr: |
      tests/fixtures/bad/symmetry-mirror-is-one-sided.yaml:12:5: error: obstacle 'rock_a' has no mirror image across x = 1500 mm: expected a polygon [[2000, 900], [1600, 900], [1600, 600], [2000, 600]]; 'rock_b' is its mirror image but is listed in symmetry.one_sided: take 'rock_b' off the list, or list 'rock_a' too
