#include "engine/sha256.h"

#include "engine/error.h"
#include "engine/file_io.h"
#include "engine/shared_library.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <vector>

namespace a3d {
namespace {

// libcrypto is loaded on the first digest (only a batch takes them), so that no other command
// maps it (engine/shared_library.h).
struct CryptoApi {
  decltype(&::EVP_MD_CTX_new) EVP_MD_CTX_new = nullptr;
  decltype(&::EVP_MD_CTX_free) EVP_MD_CTX_free = nullptr;
  decltype(&::EVP_sha256) EVP_sha256 = nullptr;
  decltype(&::EVP_DigestInit_ex) EVP_DigestInit_ex = nullptr;
  decltype(&::EVP_DigestUpdate) EVP_DigestUpdate = nullptr;
  decltype(&::EVP_DigestFinal_ex) EVP_DigestFinal_ex = nullptr;
};

const CryptoApi& crypto_api() {
  static const CryptoApi api = [] {
    const SharedLibrary crypto("libcrypto.so.3", "a SHA-256 digest", ErrorKind::kInternal);
    CryptoApi loaded;
    crypto.bind(loaded.EVP_MD_CTX_new, "EVP_MD_CTX_new");
    crypto.bind(loaded.EVP_MD_CTX_free, "EVP_MD_CTX_free");
    crypto.bind(loaded.EVP_sha256, "EVP_sha256");
    crypto.bind(loaded.EVP_DigestInit_ex, "EVP_DigestInit_ex");
    crypto.bind(loaded.EVP_DigestUpdate, "EVP_DigestUpdate");
    crypto.bind(loaded.EVP_DigestFinal_ex, "EVP_DigestFinal_ex");
    return loaded;
  }();
  return api;
}

// One digest fed in pieces; OpenSSL's context freed however the reading ends.
class Digest {
 public:
  Digest() : api_(crypto_api()), context_(api_.EVP_MD_CTX_new(), api_.EVP_MD_CTX_free) {
    if (!context_ || api_.EVP_DigestInit_ex(context_.get(), api_.EVP_sha256(), nullptr) != 1)
      throw Error(ErrorKind::kInternal, "SHA-256: OpenSSL cannot start a digest");
  }
  void update(const void* bytes, std::size_t size) {
    if (api_.EVP_DigestUpdate(context_.get(), bytes, size) != 1)
      throw Error(ErrorKind::kInternal, "SHA-256: OpenSSL cannot digest the bytes");
  }
  std::string hex() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int size = 0;
    if (api_.EVP_DigestFinal_ex(context_.get(), digest, &size) != 1)
      throw Error(ErrorKind::kInternal, "SHA-256: OpenSSL cannot finish the digest");
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string text;
    for (unsigned int i = 0; i < size; ++i) {
      text.push_back(kDigits[digest[i] >> 4]);
      text.push_back(kDigits[digest[i] & 15]);
    }
    return text;
  }

 private:
  const CryptoApi& api_;
  std::unique_ptr<EVP_MD_CTX, decltype(&::EVP_MD_CTX_free)> context_;
};

}  // namespace

std::string sha256_hex(std::string_view bytes) {
  Digest digest;
  digest.update(bytes.data(), bytes.size());
  return digest.hex();
}

std::string sha256_file_hex(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, std::strerror(errno), ErrorKind::kBadInput);
  Digest digest;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), std::streamsize(buffer.size()));
    if (in.gcount() > 0) digest.update(buffer.data(), std::size_t(in.gcount()));
  }
  if (in.bad()) throw FileError(file, "read failed", ErrorKind::kBadInput);
  return digest.hex();
}

}  // namespace a3d
