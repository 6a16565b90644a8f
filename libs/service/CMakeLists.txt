# nav::service: nav-run's navigation service (--serve): the tablenav-service/1 command codec and
# the service thread (sockets, goal preparation, events). See docs/service.md.
nav_library(service
  SOURCES src/protocol.cpp src/server.cpp src/client.cpp
  DEPS nav::run nav::dwa nav::map
  PRIVATE_DEPS nav::core nlohmann_json::nlohmann_json Threads::Threads)
