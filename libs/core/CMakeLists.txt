# nav::core: the error type and the atomic file writer every tool writes its outputs with.
nav_library(core SOURCES src/atomic_file.cpp)
