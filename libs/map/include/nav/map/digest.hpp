#pragma once
// SHA-256 (OpenSSL's libcrypto): bundles record the digest of their source map and of each file.

#include <string>
#include <string_view>

namespace nav::map {

/// Lower-case hex SHA-256 of the bytes.
std::string sha256_hex(std::string_view bytes);

}  // namespace nav::map
