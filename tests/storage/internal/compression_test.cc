#include "storage/internal/compression.h"

#include <zlib.h>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "storage/raw_amc_encoder.h"

namespace motionq::storage::internal {
namespace {

std::string AmcLikeText() {
  std::string text;
  for (int i = 0; i < 2000; ++i) text += "lfemur -12.5 3.25 " + std::to_string(i % 97) + "\n";
  return text;
}

// What schema versions 1 and 2 stored: a zlib stream from compress2.
std::string ZlibStream(std::string_view bytes) {
  uLongf size = compressBound(static_cast<uLong>(bytes.size()));
  std::string out(size, '\0');
  EXPECT_EQ(
      compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uLong>(bytes.size()), 1),
      Z_OK);
  out.resize(size);
  return out;
}

// What schema version 3 stores: one zstd frame from the encoder.
std::string ZstdFrame(std::string_view bytes, int level = kMinZstdLevel) {
  auto encoded = EncodeAmc(bytes, /*compress=*/true, level);
  EXPECT_TRUE(encoded.ok()) << encoded.status();
  return encoded.ok() ? encoded->zstd : std::string();
}

TEST(CompressionTest, ZstdRoundTripsAtEveryLevel) {
  const std::string text = AmcLikeText();
  for (int level : {kMinZstdLevel, 3, kMaxZstdLevel}) {
    auto restored = Decompress(RawCodec::kZstd, ZstdFrame(text, level), text.size());
    ASSERT_TRUE(restored.ok()) << "level " << level << ": " << restored.status();
    EXPECT_EQ(*restored, text);
  }
}

TEST(CompressionTest, ZlibRowsOfEarlierSchemasStayReadable) {
  const std::string text = AmcLikeText();
  auto restored = Decompress(RawCodec::kZlib, ZlibStream(text), text.size());
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_EQ(*restored, text);
}

TEST(CompressionTest, EmptyInputRoundTrips) {
  for (auto [codec, bytes] :
       {std::pair{RawCodec::kZstd, ZstdFrame("")}, std::pair{RawCodec::kZlib, ZlibStream("")}}) {
    auto restored = Decompress(codec, bytes, 0);
    ASSERT_TRUE(restored.ok()) << RawCodecName(codec) << ": " << restored.status();
    EXPECT_EQ(*restored, "");
  }
}

TEST(CompressionTest, DamagedMisSizedOrPaddedDataIsDataLoss) {
  const std::string text = "some AMC text some AMC text some AMC text";
  const std::string zstd = ZstdFrame(text);
  for (auto [codec, bytes] :
       {std::pair{RawCodec::kZstd, zstd}, std::pair{RawCodec::kZlib, ZlibStream(text)}}) {
    SCOPED_TRACE(RawCodecName(codec));
    EXPECT_EQ(Decompress(codec, bytes, 10).status().code(), absl::StatusCode::kDataLoss);
    EXPECT_EQ(Decompress(codec, bytes, 100).status().code(), absl::StatusCode::kDataLoss);
    EXPECT_EQ(Decompress(codec, bytes.substr(0, bytes.size() - 3), text.size()).status().code(),
              absl::StatusCode::kDataLoss);
    std::string damaged = bytes;
    damaged[damaged.size() / 2] ^= 0x5a;
    EXPECT_EQ(Decompress(codec, damaged, text.size()).status().code(), absl::StatusCode::kDataLoss);
  }
  EXPECT_EQ(Decompress(RawCodec::kZstd, zstd + "junk", text.size()).status().code(),
            absl::StatusCode::kDataLoss);
}

// Reads the whole output in pieces of `piece` bytes; the error of the first failing read.
absl::StatusOr<std::string> ReadInPieces(RawCodec codec, const std::string& compressed,
                                         std::size_t expected_size, std::size_t piece) {
  auto decompressor = Decompressor::Create(codec, compressed, expected_size);
  if (!decompressor.ok()) return decompressor.status();
  std::string out;
  std::string buffer(piece, '\0');
  while (true) {
    auto n = decompressor->Read(buffer.data(), buffer.size());
    if (!n.ok()) return n.status();
    if (*n == 0) break;
    out.append(buffer.data(), *n);
    if (out.size() > expected_size) return absl::InternalError("read past the recorded size");
  }
  return out;
}

TEST(CompressionTest, PiecesOfAnySizeGiveTheWholeOutput) {
  const std::string text = AmcLikeText();
  for (auto [codec, bytes] : {std::pair{RawCodec::kZstd, ZstdFrame(text)},
                              std::pair{RawCodec::kZlib, ZlibStream(text)}}) {
    for (std::size_t piece :
         {std::size_t{1}, std::size_t{7}, std::size_t{4096}, text.size(), text.size() + 100}) {
      SCOPED_TRACE(absl::StrCat(std::string(RawCodecName(codec)), ", pieces of ", piece));
      auto restored = ReadInPieces(codec, bytes, text.size(), piece);
      ASSERT_TRUE(restored.ok()) << restored.status();
      EXPECT_EQ(*restored, text);
    }
  }
}

TEST(CompressionTest, PieceReadsFindDamageMisSizesAndPadding) {
  const std::string text = AmcLikeText();
  const std::string zstd = ZstdFrame(text);
  for (auto [codec, bytes] :
       {std::pair{RawCodec::kZstd, zstd}, std::pair{RawCodec::kZlib, ZlibStream(text)}}) {
    SCOPED_TRACE(RawCodecName(codec));
    for (std::size_t piece : {std::size_t{1}, std::size_t{1000}}) {
      EXPECT_EQ(ReadInPieces(codec, bytes, text.size() - 1, piece).status().code(),
                absl::StatusCode::kDataLoss);
      EXPECT_EQ(ReadInPieces(codec, bytes, text.size() + 1, piece).status().code(),
                absl::StatusCode::kDataLoss);
      EXPECT_EQ(ReadInPieces(codec, bytes.substr(0, bytes.size() - 3), text.size(), piece)
                    .status()
                    .code(),
                absl::StatusCode::kDataLoss);
      EXPECT_EQ(ReadInPieces(codec, bytes + "junk", text.size(), piece).status().code(),
                absl::StatusCode::kDataLoss);
    }
  }
  // An error stays: the next read reports it again instead of carrying on.
  auto decompressor = Decompressor::Create(RawCodec::kZstd, zstd, 10);
  ASSERT_TRUE(decompressor.ok());
  char out[64];
  EXPECT_EQ(decompressor->Read(out, sizeof(out)).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(decompressor->Read(out, sizeof(out)).status().code(), absl::StatusCode::kDataLoss);
}

TEST(CompressionTest, CodecNamesRoundTripAndUnknownOnesAreDataLoss) {
  for (RawCodec codec : {RawCodec::kZlib, RawCodec::kZstd}) {
    auto parsed = ParseRawCodec(RawCodecName(codec));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, codec);
  }
  EXPECT_EQ(ParseRawCodec("lzma").status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace motionq::storage::internal
