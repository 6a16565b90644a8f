# Golden tests of nav-render's usage errors (pictures themselves: tests/unit/test_render.cpp).
program: nav-render
cases:
  - name: help_lists_layers_and_units
    args: [--help]
    exit: 0
    stdout_contains: "scale in pixels per mm, in (0, 20]"
  - name: help_lists_the_default_layers
    args: [--help]
    exit: 0
    stdout_contains: "default: obstacles,pieces,expanded,robot,goals,names"
  - name: no_arguments
    args: []
    exit: 2
    stderr_contains: "BUNDLE is required"
  - name: no_output
    args: [build/bundles/eurobot]
    exit: 2
    stderr_contains: "--output is required"
  - name: unknown_extension
    args: [build/bundles/eurobot, -o, out.jpg]
    exit: 2
    stderr: |
      nav-render: error: -o 'out.jpg': the output must end in .svg or .png
  - name: no_extension
    args: [build/bundles/eurobot, -o, out]
    exit: 2
    stderr: |
      nav-render: error: -o 'out': the output must end in .svg or .png
  - name: unknown_layer
    args: [build/bundles/eurobot, -o, out.svg, --layers, "obstacles,graphs"]
    exit: 2
    stderr: |
      nav-render: error: unknown layer 'graphs': expected all or a comma-separated list of nf, obstacles, pieces, boxes, circumscribed, expanded, graph, trajectory, path, robot, goals, names, arc
  - name: empty_layer_name
    args: [build/bundles/eurobot, -o, out.svg, --layers, "obstacles,"]
    exit: 2
    stderr_contains: "unknown layer '': expected all"
  - name: robot_at_two_numbers
    args: [build/bundles/eurobot, -o, out.svg, --robot-at, "100,200"]
    exit: 2
    stderr: |
      nav-render: error: --robot-at '100,200': expected X,Y,DEG (mm, mm, degrees)
  - name: robot_at_not_a_number
    args: [build/bundles/eurobot, -o, out.svg, --robot-at, "100,2x,0"]
    exit: 2
    stderr: |
      nav-render: error: --robot-at '100,2x,0': expected X,Y,DEG (mm, mm, degrees)
  - name: robot_at_nan
    args: [build/bundles/eurobot, -o, out.svg, --robot-at, "nan,0,0"]
    exit: 2
    stderr: |
      nav-render: error: --robot-at 'nan,0,0': expected X,Y,DEG (mm, mm, degrees)
  - name: robot_at_hex_rejected
    args: [build/bundles/eurobot, -o, out.svg, --robot-at, "0x10,0,0"]
    exit: 2
    stderr: |
      nav-render: error: --robot-at '0x10,0,0': expected X,Y,DEG (mm, mm, degrees)
  - name: robot_at_inf_rejected
    args: [build/bundles/eurobot, -o, out.svg, --robot-at, "0,inf,0"]
    exit: 2
    stderr: |
      nav-render: error: --robot-at '0,inf,0': expected X,Y,DEG (mm, mm, degrees)
  - name: pose_same_parser_as_every_tool
    args: [build/bundles/eurobot, -o, out.svg, --view-kind, collision, --pose, "100,200", --wheels, "1,1"]
    exit: 2
    stderr: |
      nav-render: error: --pose '100,200': expected X,Y,DEG (mm, mm, degrees)
  - name: scale_zero
    args: [build/bundles/eurobot, -o, out.png, --px-per-mm, "0"]
    exit: 2
    stderr: |
      nav-render: error: the scale must be in (0, 20] px/mm, got 0
  - name: scale_not_a_number
    args: [build/bundles/eurobot, -o, out.png, --px-per-mm, "fast"]
    exit: 2
    stderr_contains: "--px-per-mm"
  - name: missing_bundle
    args: [tests/fixtures/no-such-bundle, -o, out.png]
    exit: 2
    stderr: |
      tests/fixtures/no-such-bundle: error: not a bundle directory (build one with nav-map build MAP -o DIR)
  - name: map_directory_is_not_a_bundle
    args: [maps, -o, out.svg]
    exit: 2
    stderr: |
      maps/manifest.json: error: missing: this is not a bundle built by nav-map build
  - name: view_empty_rectangle
    args: [build/bundles/eurobot, -o, out.svg, --view, "1000,500,900,800"]
    exit: 2
    stderr: |
      nav-render: error: --view '1000,500,900,800': expected X0,Y0,X1,Y1 in mm with X0 < X1 and Y0 < Y1
  - name: path_layer_without_from_to
    args: [build/bundles/eurobot, -o, out.svg, --layers, "obstacles,path", --from, "400,500"]
    exit: 2
    stderr: |
      nav-render: error: the path layer needs --from X,Y and --to X,Y (mm, or goal names)
  - name: nf_layer_without_goal
    args: [build/bundles/eurobot, -o, out.svg, --layers, nf]
    exit: 2
    stderr: |
      nav-render: error: the nf layer needs --goal NAME
  - name: unknown_view_kind
    args: [build/bundles/eurobot, -o, out.svg, --view-kind, fig1]
    exit: 2
    stderr: |
      nav-render: error: --view-kind 'fig1': expected map, collision or samples
  - name: collision_view_without_wheels
    args: [build/bundles/eurobot, -o, out.svg, --view-kind, collision, --pose, "700,1000,0"]
    exit: 2
    stderr: |
      nav-render: error: --view-kind collision needs --pose X,Y,DEG and --wheels VL,VR (mm/s)
  - name: bad_wheels
    args: [build/bundles/eurobot, -o, out.svg, --view-kind, collision, --pose, "700,1000,0", --wheels, "300"]
    exit: 2
    stderr: |
      nav-render: error: --wheels '300': expected VL,VR (mm/s)
  - name: missing_trajectory_file
    args: [build/bundles/eurobot, -o, out.svg, --trajectory, tests/fixtures/no-such-run.csv]
    exit: 2
    stderr_contains: "tests/fixtures/no-such-run.csv: error: cannot read the trajectory log"
  - name: every_zero
    args: [build/bundles/eurobot, -o, out.svg, --every, "0"]
    exit: 2
    stderr: |
      nav-render: error: --every 0: expected >= 1
