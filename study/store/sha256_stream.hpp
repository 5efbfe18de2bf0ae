// SHA-256, the store's one owner of it: over bytes that arrive in pieces (an
// export streamed to its file) or, through audit.hpp's sha256_hex and the row
// chain's blob digests, over one buffer.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>

namespace heritage::study::store {

class Sha256Stream {
 public:
  Sha256Stream();
  ~Sha256Stream();
  Sha256Stream(const Sha256Stream&) = delete;
  Sha256Stream& operator=(const Sha256Stream&) = delete;
  void update(std::string_view bytes);
  // The digest of everything so far, in lowercase hex; ends the stream.
  std::string hex_final();
  // The raw 32-byte digest of everything so far; ends the stream.
  std::array<unsigned char, 32> digest_final();

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

}  // namespace heritage::study::store
