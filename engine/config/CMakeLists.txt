# Reading YAML config files with file:line:key messages. Only the parsers link it (vehicles/,
# faults/, hil/, realtime/, render/, app/): the simulation itself never sees YAML.
quadsim_engine_library(quadsim_config
  SOURCES config_node.cc input_file.cc
  PUBLIC quadsim_core yaml-cpp)
