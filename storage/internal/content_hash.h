// Content identity for uploaded files: SHA-256 (OpenSSL libcrypto) in lowercase hex.
#ifndef MOTIONQ_STORAGE_INTERNAL_CONTENT_HASH_H_
#define MOTIONQ_STORAGE_INTERNAL_CONTENT_HASH_H_

#include <string>
#include <string_view>

namespace motionq::storage::internal {

std::string Sha256Hex(std::string_view bytes);

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_CONTENT_HASH_H_
