#include "plantshadow/camera/vapix/mjpeg_parser.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

std::string Part(const std::string& boundary, const std::string& body, bool with_length = true) {
  std::string s = "--" + boundary + "\r\nContent-Type: image/jpeg\r\n";
  if (with_length) s += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  s += "\r\n" + body + "\r\n";
  return s;
}

std::string Body(std::mt19937& rng, std::size_t n) {
  std::string b(n, '\0');
  for (char& c : b) c = static_cast<char>(rng() & 0xff);
  return b;
}

TEST(BoundaryFromContentType, ReadsPlainAndQuoted) {
  EXPECT_EQ(BoundaryFromContentType("multipart/x-mixed-replace; boundary=myboundary").value(), "myboundary");
  EXPECT_EQ(BoundaryFromContentType("multipart/x-mixed-replace;boundary=\"a b;c\"").value(), "a b;c");
  EXPECT_EQ(BoundaryFromContentType("Multipart/X-Mixed-Replace; BOUNDARY=--x; charset=x").value(), "--x");
  EXPECT_EQ(BoundaryFromContentType("image/jpeg").error().code, ErrorCode::kProtocol);
  EXPECT_EQ(BoundaryFromContentType("multipart/x-mixed-replace").error().code, ErrorCode::kProtocol);
  EXPECT_EQ(BoundaryFromContentType("multipart/x-mixed-replace; boundary=").error().code, ErrorCode::kProtocol);
  EXPECT_EQ(BoundaryFromContentType("multipart/x-mixed-replace; boundary=\"open").error().code,
            ErrorCode::kProtocol);
}

TEST(MjpegParser, SplitsPartsWithLengthFedByteByByte) {
  std::mt19937 rng(7);
  // Bodies that contain the delimiter itself: only Content-Length can split them.
  const std::string b1 = "\xff\xd8" + std::string("--bnd\r\n\r\n") + Body(rng, 500) + "\xff\xd9";
  const std::string b2 = Body(rng, 3000);
  const std::string stream = "HTTP garbage before\r\n" + Part("bnd", b1) + Part("bnd", b2) + "--bnd--\r\n";
  MjpegParser parser("bnd");
  std::vector<MjpegPart> parts;
  for (char c : stream) {
    for (auto& p : parser.Feed(std::string_view(&c, 1))) parts.push_back(std::move(p));
  }
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].data, b1);
  EXPECT_EQ(parts[0].content_type, "image/jpeg");
  EXPECT_EQ(parts[1].data, b2);
  EXPECT_EQ(parser.skipped_bytes(), 21u + 2u + 2u);  // the garbage and the CRLF after each body
  EXPECT_EQ(parser.malformed_parts(), 0u);
}

TEST(MjpegParser, PartsWithoutLengthEndAtTheNextDelimiter) {
  const std::string stream = Part("x", "first", false) + Part("x", "second body", false) + "--x\r\n";
  MjpegParser parser("x");
  const auto parts = parser.Feed(stream);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].data, "first");
  EXPECT_EQ(parts[1].data, "second body");
}

TEST(MjpegParser, LfOnlyHeadersAndBoundaryWithDashes) {
  const std::string stream = "--myb\nContent-Type: image/jpeg\ncontent-length: 3\n\nabc\n--myb\n";
  MjpegParser parser("--myb");  // the header's boundary already has the dashes
  const auto parts = parser.Feed(stream);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].data, "abc");
}

TEST(MjpegParser, DropsBadLengthsAndOversizedHeadersThenRecovers) {
  MjpegParserOptions options;
  options.max_part_bytes = 100;
  options.max_header_bytes = 64;
  MjpegParser parser("b", options);
  std::string stream = "--b\r\nContent-Length: 12x\r\n\r\nzzz\r\n";       // not a number
  stream += "--b\r\nContent-Length: 1000\r\n\r\n" + std::string(50, 'q');  // above the limit
  stream += "--b\r\n" + std::string(200, 'h');                             // headers never end
  stream += Part("b", "good");
  const auto parts = parser.Feed(stream);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].data, "good");
  EXPECT_EQ(parser.malformed_parts(), 3u);
}

TEST(MjpegParser, TruncatedStreamKeepsCompletePartsAndBoundedMemory) {
  std::mt19937 rng(11);
  const std::string body = Body(rng, 1000);
  std::string stream = Part("k", body) + Part("k", body);
  stream.resize(stream.size() - 700);  // cut inside the second body
  MjpegParser parser("k");
  const auto parts = parser.Feed(stream);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].data, body);
  // Random garbage without delimiters is not kept.
  MjpegParser garbage("k");
  for (int i = 0; i < 100; ++i) {
    std::string chunk = Body(rng, 10000);
    for (char& c : chunk) if (c == '-') c = '+';
    EXPECT_TRUE(garbage.Feed(chunk).empty());
  }
  EXPECT_LT(garbage.buffered_bytes(), 20000u);
  EXPECT_EQ(garbage.skipped_bytes() + garbage.buffered_bytes(), 1000000u);
}

// The bounded fuzz run of `make test` (the long one: fuzz/run_mjpeg_fuzzer.sh,
// libFuzzer): a few thousand random mutations (byte flips, cuts, insertions of
// delimiters and headers) of well-formed streams, fed in random chunk sizes.
TEST(MjpegParser, SurvivesRandomMutationsWithBoundedMemory) {
  std::mt19937 rng(20231108);
  MjpegParserOptions options;
  options.max_part_bytes = 2000;
  options.max_header_bytes = 128;
  const std::string pieces[] = {"--q\r\n", "Content-Length: ", "99999999999999", "\r\n\r\n", "\n\n", "--q--",
                                "Content-Type: image/jpeg\r\n", "\r\n"};
  long parts = 0;
  for (int run = 0; run < 3000; ++run) {
    std::string stream;
    for (int k = 0; k < 3; ++k) stream += Part("q", Body(rng, rng() % 1500), rng() % 2 == 0);
    const int mutations = static_cast<int>(rng() % 8);
    for (int m = 0; m < mutations && !stream.empty(); ++m) {
      const std::size_t at = rng() % stream.size();
      switch (rng() % 4) {
        case 0: stream[at] = static_cast<char>(rng() & 0xff); break;
        case 1: stream.resize(at); break;
        case 2: stream.insert(at, pieces[rng() % 8]); break;
        default: stream.erase(at, rng() % 50); break;
      }
    }
    MjpegParser parser("q", options);
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 700, stream.size() - pos);
      for (const auto& part : parser.Feed(std::string_view(stream).substr(pos, n))) {
        ASSERT_LE(part.data.size(), options.max_part_bytes);
        ++parts;
      }
      ASSERT_LE(parser.buffered_bytes(), options.max_part_bytes + options.max_header_bytes + 800);
      pos += n;
    }
  }
  EXPECT_GT(parts, 3000);  // most mutated streams still yield their intact parts
}

}  // namespace
}  // namespace plantshadow
