// SHA-256 against the FIPS 180-2 example digests; files are read in 64 KiB chunks, so
// the million-'a' example also checks the chunking.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "core/util/sha256.h"

namespace fslab {
namespace {

TEST(Sha256, PublishedExamples) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileInChunks) {
  const auto path = std::filesystem::path(FSLAB_BINARY_DIR) / "test-output" / "sha256_million_a.bin";
  std::filesystem::create_directories(path.parent_path());
  {
    std::ofstream out(path, std::ios::binary);
    out << std::string(1000000, 'a');
  }
  EXPECT_EQ(sha256File(path), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  std::filesystem::remove(path);
  EXPECT_THROW(sha256File(path), InputError);
}

}  // namespace
}  // namespace fslab
