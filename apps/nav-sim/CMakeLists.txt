nav_app(nav-sim SOURCES main.cpp DEPS nav::cli_sim)
