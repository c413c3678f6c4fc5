# MAVLink 2 codec (mavlink.h): message structs, frame encoder, streaming parser. Depends on
# nothing but the standard library.
add_library(quadsim_mavlink mavlink.cc)
target_include_directories(quadsim_mavlink PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_mavlink PRIVATE quadsim_warnings)
