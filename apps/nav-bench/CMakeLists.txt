nav_app(nav-bench SOURCES main.cpp DEPS nav::cli_bench)
