nav_app(nav-render SOURCES main.cpp DEPS nav::cli)
