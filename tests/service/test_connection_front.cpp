// The connection front's two readings of a request's start (hand cases): where its header block ends, and
// whether it announces a body (which decides its lane).
#include <gtest/gtest.h>

#include <string>

#include "service/connection_front.h"

namespace nctd::service {
namespace {

TEST(ConnectionFront, TheHeaderBlockEndsAtTheFirstLineThatIsExactlyCrlf) {
  const std::string get = "GET /health HTTP/1.1\r\nHost: x\r\n\r\n";
  EXPECT_EQ(header_block_end(get), get.size());
  EXPECT_EQ(header_block_end(get + "POST /check HTTP/1.1\r\n"), get.size());  // the next request is not part
  EXPECT_EQ(header_block_end("GET / HTTP/1.1\r\n\r\n"), 18u);                 // no headers
  EXPECT_EQ(header_block_end("GET /health HTTP/1.1\r\nHost: x\r\n"), std::string::npos);
  EXPECT_EQ(header_block_end("GET /health HTTP/1.1\r\nHost: x\r\n\r"), std::string::npos);
  EXPECT_EQ(header_block_end(""), std::string::npos);
  // A line ending in a bare LF is skipped by httplib, not an end; a CRLF line after it is.
  EXPECT_EQ(header_block_end("GET / HTTP/1.1\nHost: x\n\n"), std::string::npos);
  EXPECT_EQ(header_block_end("GET / HTTP/1.1\nHost: x\n\r\n"), 25u);
  // A blank request line is a block of its own (httplib refuses it at once).
  EXPECT_EQ(header_block_end("\r\nGET"), 2u);
  EXPECT_EQ(header_block_end("\nGET"), 1u);
}

// As httplib reads requests: a body only for POST, PUT, PATCH, PRI and DELETE (review of issue 31: a GET with a
// Content-Length was held for its body, which httplib then read as the next request).
TEST(ConnectionFront, OnlyTheMethodsHttplibReadsABodyForAnnounceOne) {
  const auto none = [](const std::string& block) { return body_announced(block).none; };
  EXPECT_TRUE(none("GET /health HTTP/1.1\r\nHost: x\r\n\r\n"));
  EXPECT_TRUE(none("HEAD /health HTTP/1.1\r\n\r\n"));
  EXPECT_TRUE(none("GET /health HTTP/1.1\r\nContent-Length: 5\r\n\r\n"));
  EXPECT_TRUE(none("GET /health HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"));
  EXPECT_TRUE(none("TRACE / HTTP/1.1\r\nContent-Length: 5\r\n\r\n"));
  EXPECT_TRUE(none("get /health HTTP/1.1\r\n\r\n"));
  EXPECT_TRUE(none("\r\n"));
  for (const char* method : {"POST", "PUT", "PATCH", "PRI", "DELETE"})
    EXPECT_FALSE(none(std::string(method) + " /check HTTP/1.1\r\n\r\n")) << method;
  EXPECT_FALSE(body_announced("GET /health HTTP/1.1\r\nContent-Length: 5\r\n\r\n").has_length);
  // A name is as written before its colon: httplib does not know "Content-Length " (a blank before the colon).
  EXPECT_FALSE(body_announced("POST /check HTTP/1.1\r\nContent-Length : 7\r\n\r\n").has_length);
  EXPECT_TRUE(body_announced("POST /check HTTP/1.1\r\ncontent-length:  7 \r\n\r\n").has_length);
}

TEST(ConnectionFront, ADeclaredLengthIsReadByTheFrontUnlessChunkedOrExpectingContinue) {
  const BodyAnnounced plain = body_announced("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 1234\r\n\r\n");
  EXPECT_TRUE(plain.has_length);
  EXPECT_EQ(plain.length, 1234u);
  EXPECT_EQ(plain.declared, "1234");
  EXPECT_FALSE(plain.none);
  EXPECT_TRUE(body_announced("POST /check HTTP/1.1\r\ncontent-length:0\r\n\r\n").has_length);
  // Chunked, Expect: 100-continue (the client waits for a reply before it sends), two lengths, a length that is
  // not digits or too long, or none: the lane's reader has them.
  for (const std::string& block : {
           std::string("POST /check HTTP/1.1\r\nContent-Length: 12\r\nTransfer-Encoding: chunked\r\n\r\n"),
           std::string("POST /check HTTP/1.1\r\nContent-Length: 12\r\nExpect: 100-continue\r\n\r\n"),
           std::string("POST /check HTTP/1.1\r\nContent-Length: 12\r\nContent-Length: 12\r\n\r\n"),
           std::string("POST /check HTTP/1.1\r\nContent-Length: 1e3\r\n\r\n"),
           std::string("POST /check HTTP/1.1\r\nContent-Length: -1\r\n\r\n"),
           std::string("POST /check HTTP/1.1\r\nContent-Length: 1234567890123456789\r\n\r\n"),
           std::string("POST /check HTTP/1.1\r\nHost: x\r\n\r\n"),
       })
    EXPECT_FALSE(body_announced(block).has_length) << block;
}

}  // namespace
}  // namespace nctd::service
