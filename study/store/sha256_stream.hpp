// SHA-256 over bytes that arrive in pieces (an export streamed to its file),
// with the same lowercase-hex result as audit.hpp's sha256_hex over the whole.
#pragma once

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

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

}  // namespace heritage::study::store
