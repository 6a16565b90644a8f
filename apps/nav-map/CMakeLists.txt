nav_app(nav-map SOURCES main.cpp DEPS nav::cli)
