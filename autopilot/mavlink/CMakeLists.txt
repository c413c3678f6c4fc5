# MAVLink 2 codec (mavlink.h): message structs, frame encoder, streaming parser; and the
# ground-station session over it (gcs_session.h), which owns no socket. Depends on
# nothing but the standard library.
add_library(quadsim_mavlink mavlink.cc gcs_session.cc)
target_include_directories(quadsim_mavlink PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_mavlink PRIVATE quadsim_warnings)
