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
    args: [build/bundles/eurobot, -o, out.svg, --layers, "obstacles,graph"]
    exit: 2
    stderr: |
      nav-render: error: unknown layer 'graph': expected all or a comma-separated list of obstacles, pieces, boxes, circumscribed, expanded, robot, goals, names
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
