#pragma once
// One generated dataset ("hills", 300 x 200 cells, 2 levels) and one live server shared by the
// tests of a suite, plus helpers to check the JSON errors.
#include <gtest/gtest.h>

#include "server_test_support.hpp"

namespace voxel::test {

class HttpSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    server_ = new LiveServer(test_config(write_hills_datasets(*dir_)));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
    server_ = nullptr;
    dir_ = nullptr;
  }
  static httplib::Client client() { return server_->client(); }
  static int port() { return server_->port(); }
  static TempDir* dir_;
  static LiveServer* server_;
};

inline TempDir* HttpSuite::dir_ = nullptr;
inline LiveServer* HttpSuite::server_ = nullptr;

// A good render query on "hills"; tests append or replace parameters.
inline std::string hills_query(const std::string& extra = "") {
  return "/v1/render?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&width=96&height=64&quality=fast" + extra;
}

// Checks that `res` is the JSON error {"error": {"status", "param", "message"}} the test expects.
inline void expect_json_error(const httplib::Result& res, int status, const std::string& param,
                              const std::string& context) {
  ASSERT_TRUE(res) << context << ": no response";
  EXPECT_EQ(res->status, status) << context << ": " << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << context;
  EXPECT_EQ(res->get_header_value("Cache-Control"), "no-store") << context;
  EXPECT_FALSE(res->has_header("ETag")) << context;
  EXPECT_TRUE(res->has_header("X-Voxel-Instance")) << context;
  auto j = parse_json(res->body);
  ASSERT_TRUE(j.is_object() && j.contains("error")) << context << ": " << res->body;
  EXPECT_EQ(j["error"]["status"], status) << context;
  if (param.empty())
    EXPECT_TRUE(j["error"]["param"].is_null()) << context << ": " << res->body;
  else
    EXPECT_EQ(j["error"]["param"], param) << context << ": " << res->body;
  EXPECT_FALSE(j["error"]["message"].get<std::string>().empty()) << context;
}

}  // namespace voxel::test
