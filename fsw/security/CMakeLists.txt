# Telecommand authentication (HMAC-SHA-256 with anti-replay state): below fsw/io, above
# fsw/interfaces. OpenSSL's libcrypto for SHA-256 and constant-time comparison.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(fsw_security STATIC hmac_sha256.cpp command_auth.cpp durable_file.cpp)
target_include_directories(fsw_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fsw_security PUBLIC fsw_interfaces OpenSSL::Crypto PRIVATE project_warnings)
target_compile_options(fsw_security PRIVATE -fno-exceptions)
set_target_properties(fsw_security PROPERTIES POSITION_INDEPENDENT_CODE ON)
