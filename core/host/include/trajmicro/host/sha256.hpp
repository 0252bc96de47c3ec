// sha256 of a file (host only, through OpenSSL's libcrypto): the code generator and the native
// tests check weights files against the digests their specs and goldens record. Not built for
// cross targets (Debian's libssl-dev is the build machine's), so it is a target of its own.
#pragma once

#include <filesystem>
#include <string>

namespace trajmicro::host {

// Lowercase hex digest of the file's bytes; throws std::runtime_error if it cannot be read.
std::string sha256_of_file(const std::filesystem::path& path);

}  // namespace trajmicro::host
