#include "storage/raw_amc_encoder.h"

#include <string>

#include "gtest/gtest.h"
#include "storage/internal/compression.h"
#include "storage/internal/content_hash.h"

namespace motionq::storage {
namespace {

std::string AmcLikeText() {
  std::string text = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int i = 0; i < 20000; ++i) {
    text += std::to_string(i + 1) + "\nroot 1.5 -2.25 " + std::to_string(i % 101) + " 0 0 0\n";
  }
  return text;
}

TEST(RawAmcEncoderTest, ChunkedEncodingEqualsOneShotAndRoundTrips) {
  const std::string text = AmcLikeText();
  auto whole = EncodeAmc(text, /*compress=*/true);
  ASSERT_TRUE(whole.ok()) << whole.status();
  EXPECT_EQ(whole->content_hash, internal::Sha256Hex(text));
  EXPECT_EQ(whole->size, static_cast<std::int64_t>(text.size()));
  EXPECT_TRUE(whole->compressed);
  EXPECT_LT(whole->zstd.size(), text.size() / 4);

  for (std::size_t chunk : {std::size_t{1}, std::size_t{4093}, std::size_t{1} << 20}) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    auto encoder = RawAmcEncoder::Create(/*compress=*/true);
    ASSERT_TRUE(encoder.ok());
    for (std::size_t at = 0; at < text.size(); at += chunk) {
      ASSERT_TRUE(encoder->Append(std::string_view(text).substr(at, chunk)).ok());
    }
    auto chunked = encoder->Finish();
    ASSERT_TRUE(chunked.ok()) << chunked.status();
    EXPECT_EQ(chunked->content_hash, whole->content_hash);
    EXPECT_EQ(chunked->size, whole->size);
    auto restored = internal::Decompress(internal::RawCodec::kZstd, chunked->zstd, text.size());
    ASSERT_TRUE(restored.ok()) << restored.status();
    EXPECT_EQ(*restored, text);
  }
}

TEST(RawAmcEncoderTest, WithoutCompressionOnlyHashes) {
  auto encoded = EncodeAmc("abc", /*compress=*/false);
  ASSERT_TRUE(encoded.ok());
  EXPECT_EQ(encoded->content_hash,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(encoded->size, 3);
  EXPECT_FALSE(encoded->compressed);
  EXPECT_TRUE(encoded->zstd.empty());
}

TEST(RawAmcEncoderTest, EmptyInputGivesAFrameThatExpandsToNothing) {
  auto encoded = EncodeAmc("", /*compress=*/true);
  ASSERT_TRUE(encoded.ok());
  EXPECT_EQ(encoded->content_hash, internal::Sha256Hex(""));
  auto restored = internal::Decompress(internal::RawCodec::kZstd, encoded->zstd, 0);
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_EQ(*restored, "");
}

TEST(RawAmcEncoderTest, MisuseAndBadLevelsAreErrors) {
  EXPECT_EQ(RawAmcEncoder::Create(true, kMinZstdLevel - 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(RawAmcEncoder::Create(true, kMaxZstdLevel + 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto encoder = RawAmcEncoder::Create(true, kMaxZstdLevel);
  ASSERT_TRUE(encoder.ok());
  ASSERT_TRUE(encoder->Append("x").ok());
  ASSERT_TRUE(encoder->Finish().ok());
  EXPECT_EQ(encoder->Append("y").code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(encoder->Finish().status().code(), absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace motionq::storage
