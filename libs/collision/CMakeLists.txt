# nav::collision: the three-step arc collision check (runtime: plain doubles, no CGAL, no
# allocation per query). The slow sampled reference lives in tests/unit/test_collision.cpp.
nav_library(collision
  SOURCES src/motion.cpp
          src/world.cpp
          src/free_distance.cpp
          src/moving_discs.cpp
  DEPS nav::map nav::geometry nav::core)
