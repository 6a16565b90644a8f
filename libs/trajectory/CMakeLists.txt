# nav::trajectory: the trajectory log (nav-run --log CSV): its one writer and its one reader.
nav_library(trajectory
  SOURCES src/log.cpp
  DEPS nav::geometry nav::core)
