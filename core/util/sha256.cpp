#include "core/util/sha256.h"

#include <array>
#include <memory>

#include <openssl/evp.h>

#include "core/util/error.h"
#include "core/util/file_checks.h"

namespace fslab {
namespace {

struct MdCtxDeleter {
  void operator()(EVP_MD_CTX* ctx) const { EVP_MD_CTX_free(ctx); }
};
using MdCtx = std::unique_ptr<EVP_MD_CTX, MdCtxDeleter>;

MdCtx newSha256() {
  MdCtx ctx(EVP_MD_CTX_new());
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("sha256: OpenSSL digest initialisation failed");
  }
  return ctx;
}

std::string finishHex(EVP_MD_CTX* ctx) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int len = 0;
  if (EVP_DigestFinal_ex(ctx, digest.data(), &len) != 1) {
    throw std::runtime_error("sha256: OpenSSL digest failed");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * len);
  for (unsigned int i = 0; i < len; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 0xf]);
  }
  return hex;
}

}  // namespace

std::string sha256Hex(std::string_view data) {
  MdCtx ctx = newSha256();
  EVP_DigestUpdate(ctx.get(), data.data(), data.size());
  return finishHex(ctx.get());
}

std::string sha256File(const std::filesystem::path& path) {
  MdCtx ctx = newSha256();
  readRegularFile(path, [&](std::string_view chunk) { EVP_DigestUpdate(ctx.get(), chunk.data(), chunk.size()); });
  return finishHex(ctx.get());
}

}  // namespace fslab
