# Golden tests of 'nav-map path' and 'nav-map export-ros' usage errors, and of the planning
# options of 'nav-map build'. Queries over a real bundle: tests/unit/test_planning_bundle.cpp.
program: nav-map
cases:
  - name: path_needs_from
    args: [path, tests/fixtures/no-such-bundle, --to, "1,1"]
    exit: 2
    stderr_contains: "--from is required"
  - name: path_missing_bundle
    args: [path, tests/fixtures/no-such-bundle, --from, "1,1", --to, "2,2"]
    exit: 2
    stderr: |
      tests/fixtures/no-such-bundle: error: not a bundle directory (build one with nav-map build MAP -o DIR)
  - name: path_bad_point
    args: [path, tests/fixtures/no-such-bundle, --from, "1", --to, "2,2"]
    exit: 2
    stderr: |
      nav-map: error: --from '1': expected X,Y (mm)
  - name: path_point_spaces_and_sign_accepted
    args: [path, tests/fixtures/no-such-bundle, --from, " +1 , 1 ", --to, "2,-2e0"]
    exit: 2
    stderr: |
      tests/fixtures/no-such-bundle: error: not a bundle directory (build one with nav-map build MAP -o DIR)
  - name: path_point_nan_rejected
    args: [path, tests/fixtures/no-such-bundle, --from, "1,1", --to, "nan,2"]
    exit: 2
    stderr: |
      nav-map: error: --to 'nan,2': expected X,Y (mm)
  - name: path_point_three_numbers_rejected
    args: [path, tests/fixtures/no-such-bundle, --from, "1,1,90", --to, "2,2"]
    exit: 2
    stderr: |
      nav-map: error: --from '1,1,90': expected X,Y (mm)
  - name: export_ros_needs_goal
    args: [export-ros, tests/fixtures/no-such-bundle, -o, /tmp/x]
    exit: 2
    stderr_contains: "--goal is required"
  - name: build_resolution_must_be_positive
    args: [build, maps/u-trap.yaml, -o, /tmp/never-written, --resolution-mm, "0"]
    exit: 2
    stderr_contains: "--resolution-mm: must be a positive number, got 0"
  - name: build_corridor_not_negative
    args: [build, maps/u-trap.yaml, -o, /tmp/never-written, --corridor-mm, "-5"]
    exit: 2
    stderr_contains: "--corridor-mm"
