// The config loader: the documented default file, strict validation naming keys, overrides.
#include <gtest/gtest.h>

#include <fstream>

#include "server_test_support.hpp"
#include "voxel/config/config.hpp"
#include "voxel/core/error.hpp"

using nlohmann::json;
using voxel::Error;

namespace {

voxel::EnvLookup env(std::map<std::string, std::string> vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

// The subject of the Error that parsing `j` throws ("" if it does not throw).
std::string error_subject(const json& j) {
  try {
    voxel::config_from_json(j, "test.json");
  } catch (const Error& e) {
    return e.subject();
  }
  return "";
}

}  // namespace

TEST(Config, DocumentedDefaultFileEqualsBuiltInDefaults) {
  json file = voxel::read_config_file(std::string(VOXEL_SOURCE_DIR) + "/config/voxel.json");
  EXPECT_EQ(file, voxel::default_config_json());
  voxel::ServerConfig c = voxel::config_from_json(file, "voxel.json");
  EXPECT_EQ(c.port, 8080);
  EXPECT_EQ(voxel::config_to_json(c), file);
}

TEST(Config, PngEncoderIsNamedAndTheOldFilterKeyStillReadWithANotice) {
  auto libpng = voxel::config_from_json({{"png", {{"encoder", "libpng"}}}}, "t");
  EXPECT_EQ(libpng.png.encoder, "libpng");
  EXPECT_TRUE(libpng.notices.empty());
  // png.filter (docs/api.md until this release): "none" was the fast encoder, "adaptive" libpng.
  for (auto [filter, encoder] : {std::pair{"none", "fast"}, std::pair{"adaptive", "libpng"}}) {
    auto c = voxel::config_from_json({{"png", {{"filter", filter}}}}, "t");
    EXPECT_EQ(c.png.encoder, encoder) << filter;
    ASSERT_EQ(c.notices.size(), 1u) << filter;
    EXPECT_NE(c.notices[0].find("png.filter is deprecated"), std::string::npos) << c.notices[0];
    EXPECT_EQ(voxel::config_to_json(c)["png"], json({{"zlib_level", 1}, {"encoder", encoder}})) << filter;
  }
}

TEST(Config, PartialFileKeepsDefaults) {
  auto c = voxel::config_from_json({{"port", 9001}, {"limits", {{"max_width", 100}}}}, "t");
  EXPECT_EQ(c.port, 9001);
  EXPECT_EQ(c.limits.max_width, 100);
  EXPECT_EQ(c.limits.max_height, voxel::ServerLimits{}.max_height);
}

TEST(Config, EveryBadKeyIsNamed) {
  EXPECT_EQ(error_subject({{"prot", 80}}), "prot");
  EXPECT_EQ(error_subject({{"limits", {{"max_widht", 1}}}}), "limits.max_widht");
  EXPECT_EQ(error_subject({{"port", "80"}}), "port");
  EXPECT_EQ(error_subject({{"port", 70000}}), "port");
  EXPECT_EQ(error_subject({{"port", 80.5}}), "port");
  EXPECT_EQ(error_subject({{"threads", 0}}), "threads");
  EXPECT_EQ(error_subject({{"memory_reserve_mb", -1}}), "memory_reserve_mb");
  EXPECT_EQ(error_subject({{"memory_reserve_mb", 65537}}), "memory_reserve_mb");
  EXPECT_EQ(error_subject({{"bind", ""}}), "bind");
  EXPECT_EQ(error_subject({{"log_level", "loud"}}), "log_level");
  EXPECT_EQ(error_subject({{"png", {{"filter", "paeth"}}}}), "png.filter");
  EXPECT_EQ(error_subject({{"png", {{"zlib_level", 10}}}}), "png.zlib_level");
  EXPECT_EQ(error_subject({{"png", {{"encoder", "zopfli"}}}}), "png.encoder");
  EXPECT_EQ(error_subject({{"png", {{"encoder", "fast"}, {"filter", "none"}}}}), "png.filter");
  EXPECT_EQ(error_subject({{"limits", {{"max_distance", 0}}}}), "limits.max_distance");
  EXPECT_EQ(error_subject({{"limits", {{"max_concurrent_renders", -1}}}}), "limits.max_concurrent_renders");
  EXPECT_EQ(error_subject({{"timeouts", {{"read_s", 0}}}}), "timeouts.read_s");
  EXPECT_EQ(error_subject({{"timeouts", 5}}), "timeouts");
  EXPECT_EQ(error_subject({{"maps", {{{"name", "../up"}, {"color", "c.png"}, {"height", "h.png"}}}}}), "maps[0].name");
  EXPECT_EQ(error_subject({{"maps", {{{"name", "a"}, {"color", "c.png"}}}}}), "maps[0].height");
  EXPECT_EQ(error_subject({{"maps",
                            {{{"name", "a"}, {"color", "c"}, {"height", "h"}},
                             {{"name", "a"}, {"color", "c"}, {"height", "h"}}}}}),
            "maps[1].name");
  EXPECT_EQ(error_subject(json::array()), "config");
}

TEST(Config, EnvironmentOverridesFileAndFlagsOverrideEnvironment) {
  voxel::test::TempDir dir;
  std::ofstream(dir / "c.json") << R"({"port": 1234, "bind": "127.0.0.1", "threads": 3})";
  auto c = voxel::load_server_config(dir / "c.json", env({{"VOXEL_PORT", "2345"}, {"VOXEL_THREADS", "5"}}), {});
  EXPECT_EQ(c.port, 2345);
  EXPECT_EQ(c.threads, 5);
  EXPECT_EQ(c.bind, "127.0.0.1");
  voxel::ConfigFlags flags;
  flags.port = 3456;
  flags.datasets = "/srv/data";
  c = voxel::load_server_config(dir / "c.json", env({{"VOXEL_PORT", "2345"}, {"VOXEL_DATASETS", "/x"}}), flags);
  EXPECT_EQ(c.port, 3456);
  EXPECT_EQ(c.datasets, "/srv/data");
}

TEST(Config, BadOverridesNameTheVariableOrFlag) {
  auto subject_of = [](const voxel::EnvLookup& e, const voxel::ConfigFlags& f) {
    try {
      voxel::load_server_config("", e, f);
    } catch (const Error& err) {
      return err.subject();
    }
    return std::string();
  };
  EXPECT_EQ(subject_of(env({{"VOXEL_PORT", "eighty"}}), {}), "VOXEL_PORT");
  EXPECT_EQ(subject_of(env({{"VOXEL_PORT", "80x"}}), {}), "VOXEL_PORT");
  EXPECT_EQ(subject_of(env({{"VOXEL_THREADS", "0"}}), {}), "VOXEL_THREADS");
  EXPECT_EQ(subject_of(env({{"VOXEL_LOG_LEVEL", "chatty"}}), {}), "VOXEL_LOG_LEVEL");
  voxel::ConfigFlags flags;
  flags.port = 70000;
  EXPECT_EQ(subject_of(env({}), flags), "--port");
  flags = {};
  flags.bind = "";
  EXPECT_EQ(subject_of(env({}), flags), "--bind");
}

TEST(Config, MissingOrBrokenFileIsNamed) {
  voxel::test::TempDir dir;
  try {
    voxel::load_server_config(dir / "absent.json", env({}), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), dir / "absent.json");
  }
  std::ofstream(dir / "broken.json") << "{\"port\": 80,";
  try {
    voxel::load_server_config(dir / "broken.json", env({}), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), dir / "broken.json");
  }
  std::ofstream(dir / "typo.json") << R"({"limits": {"max_width": "wide"}})";
  try {
    voxel::load_server_config(dir / "typo.json", env({}), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "limits.max_width");
    EXPECT_NE(std::string(e.what()).find("typo.json"), std::string::npos) << e.what();
  }
}

// Issue 31: `instance` and the CORS origins go into response headers; a CR/LF in them split a
// header (and a 100 KB instance name broke every response) on the loader that took any string.
TEST(Config, StringsThatReachHeadersRefuseControlCharacters) {
  EXPECT_EQ(error_subject({{"instance", "a\r\nSet-Cookie: x=1"}}), "instance");
  EXPECT_EQ(error_subject({{"instance", "tab\there"}}), "instance");
  EXPECT_EQ(error_subject({{"instance", std::string(100000, 'a')}}), "instance");
  EXPECT_EQ(error_subject({{"instance", "replica-1:8080"}}), "");
  EXPECT_EQ(error_subject({{"cors", {{"allowed_origins", {"https://a.example\r\nX-Evil: 1"}}}}}),
            "cors.allowed_origins");
  EXPECT_EQ(error_subject({{"cors", {{"allowed_origins", {"https://a.example:8443"}}}}}), "");
  auto subject_of_env = [](const std::string& value) {
    try {
      voxel::load_server_config("", env({{"VOXEL_INSTANCE", value}}), {});
    } catch (const Error& e) {
      return e.subject();
    }
    return std::string();
  };
  EXPECT_EQ(subject_of_env("x\ny"), "VOXEL_INSTANCE");
  EXPECT_EQ(subject_of_env("replica-2"), "");
}
