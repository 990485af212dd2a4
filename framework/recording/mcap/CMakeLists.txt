# MCAP files (https://mcap.dev/spec): the writer, the reader and chunk compression. DDS-free.
ambidex_library(NAME ambidex_mcap SHARED EXPORT_NAME mcap
  SOURCES compression.cpp reader.cpp writer.cpp
  DEPS fmt::fmt
  PRIVATE_DEPS spdlog::spdlog ZLIB::ZLIB PkgConfig::zstd PkgConfig::lz4)
