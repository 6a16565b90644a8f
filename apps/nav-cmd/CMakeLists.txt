nav_app(nav-cmd SOURCES main.cpp DEPS nav::cli_cmd)
