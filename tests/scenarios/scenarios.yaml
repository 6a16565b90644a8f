# The closed-loop scenario suite (tests/scenarios/scenario_test.cpp runs it in-process):
# nav-run --bus sim on the bundled maps. `expect: reached` runs must reach their goal;
# `expect: failed` runs must exit 1 with `message` in their output. Every run's logged true poses
# are checked for contact independently of the controller (exact polygon intersection).
# Noise and latency (params/noisy.yaml): 40 ms command latency, 0.05 mm encoder ticks, 0.5 %
# wheel slip.
defaults:
  noisy: [--params, tests/scenarios/params/noisy.yaml]
scenarios:
  # Both rankings x the four samplers, noise and latency on, across the Eurobot table.
  - {name: eurobot-dwa-grid, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, target, --ranking, dwa, --sampling, grid]}
  - {name: eurobot-dwa-radial, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, target, --ranking, dwa, --sampling, radial]}
  - {name: eurobot-dwa-stochastic-grid, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, far_left, --ranking, dwa, --sampling, stochastic-grid, --seed, "3"]}
  - {name: eurobot-dwa-stochastic-radial, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, far_right, --ranking, dwa, --sampling, stochastic-radial, --seed, "4"]}
  - {name: eurobot-gdwa-grid, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, target, --ranking, gdwa-rhc, --sampling, grid]}
  - {name: eurobot-gdwa-radial, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, stage_front, --ranking, gdwa-rhc, --sampling, radial]}
  - {name: eurobot-gdwa-stochastic-grid, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, far_left, --ranking, gdwa-rhc, --sampling, stochastic-grid, --seed, "5"]}
  - {name: eurobot-gdwa-stochastic-radial, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, far_right, --ranking, gdwa-rhc, --sampling, stochastic-radial, --seed, "6"]}
  - {name: eurobot-reverse-trip-dwa, map: eurobot, noisy: true, args: [--start, "2600,500,180", --goal, "400,500,0", --ranking, dwa, --sampling, radial]}
  - {name: eurobot-reverse-trip-gdwa, map: eurobot, noisy: true, args: [--start, "2550,1750,180", --goal, start, --ranking, gdwa-rhc, --sampling, radial]}
  # The paper's simulated scene (Fig. 5).
  - {name: fig5-dwa-radial, map: paper-fig5, noisy: true, args: [--start, "250,250,0", --goal, target, --ranking, dwa, --sampling, radial]}
  - {name: fig5-gdwa-radial, map: paper-fig5, noisy: true, args: [--start, "250,250,0", --goal, target, --ranking, gdwa-rhc, --sampling, radial]}
  - {name: fig5-dwa-stochastic-grid, map: paper-fig5, noisy: true, args: [--start, "250,250,0", --goal, middle, --ranking, dwa, --sampling, stochastic-grid]}
  - {name: fig5-gdwa-grid, map: paper-fig5, noisy: true, args: [--start, "2700,1700,-90", --goal, start, --ranking, gdwa-rhc, --sampling, grid]}
  # The concave obstacle of Fig. 1.
  - {name: fig1-dwa-radial, map: concave-fig1, noisy: true, args: [--start, "400,1000,0", --goal, target, --ranking, dwa]}
  - {name: fig1-gdwa-radial, map: concave-fig1, noisy: true, args: [--start, "400,1000,0", --goal, notch, --ranking, gdwa-rhc]}
  # The U-shaped trap: global information gets both rankings around it.
  - {name: utrap-dwa-global, map: u-trap, noisy: true, args: [--start, "500,1000,0", --goal, target, --ranking, dwa]}
  - {name: utrap-gdwa, map: u-trap, noisy: true, args: [--start, "500,1000,0", --goal, target, --ranking, gdwa-rhc]}
  # ... and without it, DWA aiming straight at the goal drives into the pocket and stalls
  # there: the local minimum of the paper (documented failure, expected).
  - {name: utrap-dwa-local-minimum, map: u-trap, expect: failed, message: "goal not reached within 25 s", args: [--start, "500,1000,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/no-global.yaml]}
  # A narrow passage: 10 mm between the robot's side and the middle wall, the totem above.
  - {name: narrow-passage-dwa, map: eurobot, noisy: true, args: [--start, "1000,450,0", --goal, "2000,450,0", --ranking, dwa]}
  - {name: narrow-passage-gdwa, map: eurobot, noisy: true, args: [--start, "1000,450,0", --goal, "2000,450,0", --ranking, gdwa-rhc]}
  # A shape change mid-mission (the arm opens for one leg).
  - {name: mission-shape-change, map: eurobot, noisy: true, args: [--start, "400,500,0", --mission, tests/scenarios/missions/shape-change.yaml]}
  # A no-reverse leg.
  - {name: mission-no-reverse-leg, map: eurobot, noisy: true, args: [--start, "400,500,0", --mission, tests/scenarios/missions/no-reverse.yaml]}
  # An opponent crossing the path.
  - {name: opponent-crossing, map: eurobot, noisy: true, args: [--start, "400,500,0", --goal, target, --opponent, tests/scenarios/opponent-crossing.yaml]}
  # Dead reckoning says the robot starts 5 mm inside the middle wall; it backs out and goes.
  - {name: start-5mm-inside-obstacle, map: eurobot, args: [--start, "1315,200,0", --goal, target, --params, tests/scenarios/params/start-inside.yaml]}
  # No path: the goal is walled in. Exit 1, a clear message, the robot does not move.
  - {name: no-path-enclosed-goal, map: tests/scenarios/maps/enclosed, expect: failed, message: "no path from (500, 1000) to the goal at (2200, 1000)", args: [--start, "500,1000,0", --goal, inside]}
  # Found by the soak (docs/testing.md): a turn on the spot blocked by a parked opponent ...
  - {name: turn-blocked-by-opponent-dwa, map: eurobot, noisy: true, args: [--start, "600,1000,-90", --goal, "600,1300,90", --ranking, dwa, --opponent, tests/scenarios/opponent-parked-close.yaml]}
  - {name: turn-blocked-by-opponent-gdwa, map: eurobot, noisy: true, args: [--start, "600,1000,-90", --goal, "600,1300,90", --ranking, gdwa-rhc, --opponent, tests/scenarios/opponent-parked-close.yaml]}
  # ... an opponent on the NF's way, which GDWA/RHC must go round by the planned path ...
  - {name: opponent-on-nf-route-gdwa, map: u-trap, noisy: true, args: [--start, "2600,900,180", --goal, "500,700,180", --ranking, gdwa-rhc, --opponent, tests/scenarios/opponent-parked-below-trap.yaml, --time-limit-s, "30"]}
  # ... a robot wedged below the stage with its 40 mm grown outline overlapping (slip ate into the
  # margin), between the stage and a pillar, that froze until the time limit ...
  - {name: wedged-in-margin-gdwa, map: eurobot, args: [--start, "1932,1516,64", --goal, "422,981,101", --ranking, gdwa-rhc, --sampling, stochastic-radial, --seed, "4", --params, tests/scenarios/params/soak.yaml, --time-limit-s, "30"]}
  # ... and no path with an opponent on the table is reported at once, not at the time limit.
  - {name: no-path-with-opponent, map: tests/scenarios/maps/enclosed, expect: failed, message: "no path from (500, 1000) to the goal at (2200, 1000)", args: [--start, "500,1000,0", --goal, inside, --opponent, tests/scenarios/opponent-patrol-enclosed.yaml, --time-limit-s, "5"]}
  # The match's sensors (params/sensing.yaml, docs/sensing.md): localisation at 10 Hz fused with
  # odometry, the opponents seen only through the simulated detector (10 Hz, 15 mm, 80 ms late,
  # 10 % missed) and predicted at their estimated velocity. `arrive` checks the true final
  # position against the goal.
  - {name: sensing-two-opponents-crossing, map: eurobot, arrive: [2600, 500, 20], args: [--start, "400,500,0", --goal, target, --params, tests/scenarios/params/sensing.yaml, --opponent, tests/scenarios/opponent-cross-a.yaml, --opponent, tests/scenarios/opponent-cross-b.yaml]}
  - {name: sensing-head-on-corridor-dwa, map: tests/scenarios/maps/corridor, arrive: [2650, 1000, 20], args: [--start, "350,1000,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/sensing.yaml, --opponent, tests/scenarios/opponent-head-on.yaml]}
  - {name: sensing-head-on-corridor-gdwa, map: tests/scenarios/maps/corridor, arrive: [2650, 1000, 20], args: [--start, "350,1000,0", --goal, target, --ranking, gdwa-rhc, --params, tests/scenarios/params/sensing.yaml, --opponent, tests/scenarios/opponent-head-on.yaml]}
  - {name: sensing-never-yields-dwa, map: eurobot, arrive: [2600, 500, 20], args: [--start, "400,500,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/sensing.yaml, --opponent, tests/scenarios/opponent-never-yields.yaml]}
  - {name: sensing-never-yields-gdwa, map: eurobot, arrive: [2600, 500, 20], args: [--start, "400,500,0", --goal, target, --ranking, gdwa-rhc, --params, tests/scenarios/params/sensing.yaml, --opponent, tests/scenarios/opponent-never-yields.yaml]}
  # A localisation outage of 3 s mid-run (dead reckoning, the margin widens), and a lying
  # localisation: 2 % outliers and a 1 s burst of them, refused by the χ² gate.
  - {name: sensing-localisation-outage, map: eurobot, arrive: [2550, 1750, 20], args: [--start, "400,500,0", --goal, far_right, --params, tests/scenarios/params/outage.yaml]}
  - {name: sensing-outlier-burst, map: eurobot, arrive: [2550, 1750, 20], args: [--start, "400,500,0", --goal, far_right, --params, tests/scenarios/params/outliers.yaml]}
  # Placed by hand 60 mm and 3° off the start it is told: the localisation is outside the χ²
  # gate at first; the filter relocalises on measurements that agree with each other.
  - {name: sensing-start-off, map: eurobot, arrive: [2550, 1750, 20], args: [--start, "400,500,0", --goal, far_right, --params, tests/scenarios/params/start-off.yaml]}
  # A harsher robot than noisy.yaml (params/harsh.yaml: 60 ms latency, 8 ticks/mm, 1 % slip),
  # with localisation, on tables it was not tuned on: a double U-trap, a slalom of walls touching
  # the edges, a dense table; both rankings; and an opponent that never gives way.
  - {name: harsh-double-utrap-dwa, map: tests/scenarios/maps/double-utrap, arrive: [2700, 1000, 20], args: [--start, "400,1000,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/harsh.yaml]}
  - {name: harsh-double-utrap-gdwa, map: tests/scenarios/maps/double-utrap, arrive: [2700, 1000, 20], args: [--start, "400,1000,0", --goal, target, --ranking, gdwa-rhc, --params, tests/scenarios/params/harsh.yaml]}
  - {name: harsh-slalom-dwa, map: tests/scenarios/maps/slalom, arrive: [2650, 1650, 20], args: [--start, "350,350,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/harsh.yaml]}
  - {name: harsh-slalom-gdwa, map: tests/scenarios/maps/slalom, arrive: [2650, 1650, 20], args: [--start, "350,350,0", --goal, target, --ranking, gdwa-rhc, --params, tests/scenarios/params/harsh.yaml]}
  - {name: harsh-dense-dwa, map: tests/scenarios/maps/dense, arrive: [2750, 1000, 20], args: [--start, "300,1000,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/harsh.yaml]}
  - {name: harsh-dense-gdwa, map: tests/scenarios/maps/dense, arrive: [2750, 1000, 20], args: [--start, "300,1000,0", --goal, target, --ranking, gdwa-rhc, --params, tests/scenarios/params/harsh.yaml]}
  - {name: harsh-never-yields-dwa, map: eurobot, arrive: [2600, 500, 20], args: [--start, "400,500,0", --goal, target, --ranking, dwa, --params, tests/scenarios/params/harsh.yaml, --opponent, tests/scenarios/opponent-never-yields.yaml]}
  - {name: harsh-never-yields-gdwa, map: eurobot, arrive: [2600, 500, 20], args: [--start, "400,500,0", --goal, target, --ranking, gdwa-rhc, --params, tests/scenarios/params/harsh.yaml, --opponent, tests/scenarios/opponent-never-yields.yaml]}
  # Docking (docs/docking.md): goals only the exact outline at the goal's heading fits, reached
  # along a planned approach — into a pocket 20 mm wider than the robot, reversing up to a rack,
  # facing the table's edge 15 mm from it; ideal (within 5 mm) and noisy (within 20 mm).
  - {name: dock-pocket, map: tests/scenarios/maps/docking, arrive: [1500, 1550, 5], args: [--start, "500,1000,0", --goal, pocket]}
  - {name: dock-rack-reversing, map: tests/scenarios/maps/docking, arrive: [2590, 500, 5], args: [--start, "500,1000,0", --goal, rack]}
  - {name: dock-wall, map: tests/scenarios/maps/docking, arrive: [600, 155, 5], args: [--start, "500,1000,0", --goal, wall]}
  # No single stretch leads in (the totem ahead, crate_b behind): along an arc to a junction, a
  # turn on the spot there, then straight in.
  - {name: dock-turn-on-the-way-in, map: eurobot, arrive: [1845, 826, 5], args: [--start, "2142,1319,-69", --goal, "1845,826,16"]}
  - {name: dock-turn-on-the-way-in-noisy, map: eurobot, noisy: true, arrive: [1845, 826, 20], args: [--start, "2142,1319,-69", --goal, "1845,826,16"]}
  - {name: dock-pocket-noisy, map: tests/scenarios/maps/docking, noisy: true, arrive: [1500, 1550, 20], args: [--start, "500,1000,0", --goal, pocket, --ranking, gdwa-rhc]}
  - {name: dock-rack-reversing-noisy, map: tests/scenarios/maps/docking, noisy: true, arrive: [2590, 500, 20], args: [--start, "500,1000,0", --goal, rack, --ranking, gdwa-rhc]}
  - {name: dock-wall-noisy, map: tests/scenarios/maps/docking, noisy: true, arrive: [600, 155, 20], args: [--start, "500,1000,0", --goal, wall]}
