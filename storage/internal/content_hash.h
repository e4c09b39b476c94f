// Content identity for uploaded files: SHA-256 (OpenSSL libcrypto) in lowercase hex, in one go or
// incrementally (Sha256Digest) for bytes that arrive in chunks.
#ifndef MOTIONQ_STORAGE_INTERNAL_CONTENT_HASH_H_
#define MOTIONQ_STORAGE_INTERNAL_CONTENT_HASH_H_

#include <memory>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

typedef struct evp_md_ctx_st EVP_MD_CTX;

namespace motionq::storage::internal {

std::string Sha256Hex(std::string_view bytes);

// Not thread-safe. Errors (INTERNAL: OpenSSL failed) are sticky and surface from FinishHex.
class Sha256Digest {
 public:
  Sha256Digest();
  void Update(std::string_view bytes);
  // The lowercase hex digest of everything updated. Call once.
  absl::StatusOr<std::string> FinishHex();

 private:
  struct FreeContext {
    void operator()(EVP_MD_CTX* context) const;
  };
  std::unique_ptr<EVP_MD_CTX, FreeContext> context_;
  bool ok_ = true;
};

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_CONTENT_HASH_H_
