# DDS Security's files: a test CA and identities (OpenSSL's libcrypto), the governance and
# permissions documents, and the grants a graph needs (`ambidex security init`).
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
target_sources(ambidex_framework PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/access_documents.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/security_directory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_pki.cpp)
target_link_libraries(ambidex_framework PRIVATE OpenSSL::Crypto)
