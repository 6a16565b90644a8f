nav_library(core)
