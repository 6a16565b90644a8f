# Golden tests of nav-bench's usage and input errors (timings themselves: tests/CMakeLists.txt
# runs every subcommand and validates its JSON against docs/nav-bench.schema.json).
program: nav-bench
cases:
  - name: help_teaches_timer_and_exit_codes
    args: [--help]
    exit: 0
    stdout_contains: "Exit codes: 0 done, 2 bad input or usage."
  - name: help_names_the_references
    args: [collision, --help]
    exit: 0
    stdout_contains: "the same exact check on every edge (all-edges)"
  - name: no_arguments
    args: []
    exit: 2
    stderr_contains: "A subcommand is required"
  - name: unknown_benchmark
    args: [collisions, maps/eurobot.yaml]
    exit: 2
    stderr: |
      nav-bench: error: unknown benchmark 'collisions': expected collision, samplers, cycle, graph, nf, decompose or scaling (see nav-bench --help)
  - name: no_input
    args: [cycle]
    exit: 2
    stderr_contains: "INPUT is required"
  - name: missing_input
    args: [collision, maps/nosuch.yaml]
    exit: 2
    stderr: |
      nav-bench: error: 'maps/nosuch.yaml': no such bundle directory or map file
  - name: bad_map_reports_its_location
    args: [collision, tests/fixtures/bad/self-intersecting.yaml]
    exit: 2
    stderr_contains: "tests/fixtures/bad/self-intersecting.yaml:"
  - name: negative_iterations
    args: [collision, maps/eurobot.yaml, --iterations, "-3"]
    exit: 2
    stderr: |
      nav-bench: error: --iterations -3: expected >= 1 (or 0: defaults)
  - name: iterations_not_a_number
    args: [collision, maps/eurobot.yaml, --iterations, many]
    exit: 2
    stderr_contains: "--iterations"
  - name: unknown_sampler
    args: [cycle, maps/eurobot.yaml, --sampling, spiral]
    exit: 2
    stderr: |
      nav-bench: error: --sampling 'spiral': expected grid, radial, stochastic-grid or stochastic-radial
  - name: resolution_out_of_range
    args: [samplers, maps/eurobot.yaml, --resolution, "1"]
    exit: 2
    stderr: |
      nav-bench: error: --resolution 1: expected 2 ... 200
  - name: unknown_shape
    args: [collision, maps/eurobot.yaml, --shape, wide]
    exit: 2
    stderr: |
      nav-bench: error: --shape 'wide': the bundle has the robot shapes default, arm_open
  - name: unknown_goal
    args: [nf, maps/eurobot.yaml, --goal, nowhere, --iterations, "1"]
    exit: 2
    stderr_contains: "--goal 'nowhere': the map has the goals start, target"
  - name: nf_resolution_not_positive
    args: [nf, maps/eurobot.yaml, --resolution-mm, "0", --iterations, "1"]
    exit: 2
    stderr: |
      nav-bench: error: --resolution-mm: expected a positive number of mm
  - name: option_of_another_benchmark
    args: [collision, maps/eurobot.yaml, --sampling, grid]
    exit: 2
    stderr_contains: "were not expected: grid --sampling"
  - name: scaling_bad_iterations
    args: [scaling, --iterations, "-1", -o, build/nav-bench-never]
    exit: 2
    stderr: |
      nav-bench: error: --iterations -1: expected >= 1 (or 0: defaults)
