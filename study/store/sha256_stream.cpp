#include "study/store/sha256_stream.hpp"

#include <openssl/evp.h>

#include <array>

#include "common/check.hpp"

namespace heritage::study::store {

struct Sha256Stream::Context {
  EVP_MD_CTX* md = EVP_MD_CTX_new();
  ~Context() { EVP_MD_CTX_free(md); }
};

Sha256Stream::Sha256Stream() : ctx_(std::make_unique<Context>()) {
  CHECK(ctx_->md != nullptr);
  CHECK_EQ(EVP_DigestInit_ex(ctx_->md, EVP_sha256(), nullptr), 1);
}

Sha256Stream::~Sha256Stream() = default;

void Sha256Stream::update(std::string_view bytes) { CHECK_EQ(EVP_DigestUpdate(ctx_->md, bytes.data(), bytes.size()), 1); }

std::array<unsigned char, 32> Sha256Stream::digest_final() {
  std::array<unsigned char, 32> digest{};
  unsigned int length = 0;
  CHECK_EQ(EVP_DigestFinal_ex(ctx_->md, digest.data(), &length), 1);
  CHECK_EQ(length, 32u);
  return digest;
}

std::string Sha256Stream::hex_final() {
  const auto digest = digest_final();
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * digest.size());
  for (std::size_t i = 0; i < digest.size(); ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 15];
  }
  return out;
}

}  // namespace heritage::study::store
