# Recording and replay: the MCAP format library (mcap/, no DDS) and, on top of it and the
# runtime's transport, the recorder and the player of DDS topics (ambidex_recording).
add_subdirectory(mcap)
