// Request smuggling (issue 31, item 1): the front and httplib must read the same body length, or
// the rest of the bytes is served as a second request nobody sent. Every case sends a first
// request whose framing two parsers could read differently with a whole second request behind it:
// exactly one response must come back, a 4xx, and the connection must close, so the smuggled
// request is never answered. Each fails on the front that read no body on GET (the body was then
// served as a request of its own) or kept the connection after a bad header line.
#include <gtest/gtest.h>

#include "http_fixture.hpp"
#include "raw_connection.hpp"

namespace {

using namespace std::chrono_literals;
using voxel::test::Raw;

class RequestFraming : public voxel::test::HttpSuite {
 protected:
  // The second request, hidden in the first one's body: a render nobody asked for.
  static std::string smuggled() { return "GET " + voxel::test::hills_query() + " HTTP/1.1\r\nHost: x\r\n\r\n"; }

  // Sends `first` with `smuggled()` right behind it; expects one `status` and a closed connection.
  void expect_one_answer_and_close(const std::string& first, int status, const std::string& context) {
    Raw r(port());
    ASSERT_TRUE(r.connected());
    ASSERT_TRUE(r.send_text(first + smuggled())) << context;
    const std::string reply = r.read_until(5s);
    EXPECT_EQ(Raw::count(reply, "HTTP/1.1 "), 1) << context << ":\n" << reply;
    EXPECT_EQ(reply.rfind("HTTP/1.1 " + std::to_string(status), 0), 0u) << context << ":\n" << reply;
    EXPECT_EQ(reply.find("image/png"), std::string::npos) << context << ": the smuggled render was served";
    EXPECT_TRUE(r.closed_by_server()) << context << ": the connection stayed open";
  }
};

TEST_F(RequestFraming, ABodyOnGetHeadOrOptionsIsRefusedAndTheConnectionCloses) {
  const std::string body = smuggled();
  for (const char* method : {"GET", "HEAD", "OPTIONS", "DELETE", "PUT"}) {
    // The body is the smuggled request itself: Content-Length covers it exactly.
    Raw r(port());
    ASSERT_TRUE(r.connected());
    ASSERT_TRUE(r.send_text(std::string(method) + " /v1/datasets HTTP/1.1\r\nHost: x\r\nContent-Length: " +
                            std::to_string(body.size()) + "\r\n\r\n" + body));
    const std::string reply = r.read_until(5s);
    EXPECT_EQ(Raw::count(reply, "HTTP/1.1 "), 1) << method << ":\n" << reply;
    EXPECT_EQ(reply.rfind("HTTP/1.1 400", 0), 0u) << method << ":\n" << reply;
    EXPECT_NE(reply.find("\"param\":\"body\""), std::string::npos) << method << ":\n" << reply;
    EXPECT_TRUE(r.closed_by_server()) << method;
  }
}

TEST_F(RequestFraming, AChunkedBodyOnGetIsRefused) {
  expect_one_answer_and_close("GET /v1/datasets HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
                              400, "chunked GET");
}

TEST_F(RequestFraming, WhitespaceBeforeTheColonIsRefused) {
  // RFC 9112 5.1: a server MUST reject it with 400. The front used to read it as Content-Length
  // where httplib did not.
  const std::string body = R"({"keyframes": []})";
  expect_one_answer_and_close("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Length : " +
                                  std::to_string(body.size()) + "\r\n\r\n" + body,
                              400, "Content-Length :");
  expect_one_answer_and_close("GET /v1/datasets HTTP/1.1\r\nHost: x\r\nX-Thing\t: 1\r\n\r\n", 400, "tab before colon");
}

TEST_F(RequestFraming, FoldedHeaderLinesAreRefused) {
  expect_one_answer_and_close("GET /v1/datasets HTTP/1.1\r\nHost: x\r\nX-Long: a\r\n b\r\n\r\n", 400, "obs-fold");
  expect_one_answer_and_close(
      "POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n\t5\r\n\r\n{}", 400,
      "obs-fold continuing Content-Length");
}

TEST_F(RequestFraming, TransferCodingsOtherThanChunkedAre501) {
  for (const char* coding : {"gzip", "chunked, gzip", "gzip, chunked", "identity"})
    expect_one_answer_and_close(
        std::string("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: ") + coding +
            "\r\n\r\n0\r\n\r\n",
        501, coding);
  expect_one_answer_and_close("POST /v1/flyover?dataset=hills HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
                              400, "chunked on HTTP/1.0");
}

TEST_F(RequestFraming, AHeaderLineWithoutAColonIsRefusedAndCloses) {
  expect_one_answer_and_close("GET /v1/datasets HTTP/1.1\r\nHost: x\r\nNoColonHere\r\n\r\n", 400, "no colon");
}

TEST_F(RequestFraming, WellFramedRequestsStillKeepTheConnection) {
  // Content-Length: 0 on a GET is no body; a pipelined GET behind it is a real second request.
  Raw r(port());
  ASSERT_TRUE(r.connected());
  ASSERT_TRUE(
      r.send_text("GET /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n"
                  "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"));
  const std::string reply = r.read_until(5s, 2);
  EXPECT_EQ(Raw::count(reply, "HTTP/1.1 200"), 2) << reply;
  EXPECT_FALSE(r.closed_by_server());
}

}  // namespace
