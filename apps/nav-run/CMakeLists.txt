nav_app(nav-run SOURCES main.cpp DEPS nav::cli_run)
