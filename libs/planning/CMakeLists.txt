# nav::planning: tangent graph, shortest-path queries, navigation-function grids. Plain doubles,
# no CGAL: the queries and NF reading run on the robot. Depends on nav::map (model, bundle) only,
# not on nav::map_offline; nav-map build calls add_planning_artefacts from libs/cli.
nav_library(planning
  SOURCES src/convex_set.cpp
          src/tangent_graph.cpp
          src/path_planner.cpp
          src/nav_function.cpp
          src/artefacts.cpp
          src/goal_nav_function.cpp
  DEPS nav::map nav::geometry nav::core)
