// Inputs where they live (issue 26): `voxel ingest` reads COGs from a real nginx on 127.0.0.1
// through /vsicurl/, plain http:// URLs, /vsis3/, /vsigs/ and /vsiaz/ (nginx serving a folder as
// bucket/key, each store's endpoint option pointed at it, requests unsigned or signed with a
// made-up key nginx ignores) and from a zip (/vsizip/, local and over /vsicurl/), to the same
// tiles as the same files read locally, with ranged reads only; a missing, unreachable or
// half-sent input is an error naming it, exit 2, no dataset. Every GDAL request is bounded (--config GDAL_HTTP_TIMEOUT
// / MAX_RETRY) and every run is under `timeout`.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/nginx.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using voxel::test::run_command;

std::string q(const std::string& s) { return "'" + s + "'"; }
std::string data(const std::string& name) { return std::string(VOXEL_SOURCE_DIR) + "/data/" + name; }

// Bounds every HTTP request GDAL makes, so that no test can hang on the network.
const std::string kBounded =
    " --config GDAL_HTTP_TIMEOUT 20 --config GDAL_HTTP_CONNECTTIMEOUT 5 --config GDAL_HTTP_MAX_RETRY 0";

struct Run {
  int status = -1;
  std::string output;
};
Run run_voxel(const std::string& args) {
  auto [status, out] = run_command("timeout 180 " + q(VOXEL_BINARY) + " " + args);
  return {status, out};
}

// The sha256 of every tile of a dataset, by relative path (one line each, sorted).
std::string tile_hashes(const std::string& dataset) {
  return run_command("cd " + q(dataset) + " && find L* -name '*.png' | sort | xargs sha256sum").second;
}

// No dataset and no temporary folder of one beside it.
void expect_nothing_written(const fs::path& out) {
  EXPECT_FALSE(fs::exists(out)) << out;
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().rfind("." + out.filename().string(), 0), std::string::npos)
        << "left behind: " << e.path();
}

class RemoteInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (access(voxel::test::kNginx, X_OK) != 0) return;
    dir_ = new voxel::test::TempDir;
    const std::string prefix = dir_->path().string();
    fs::create_directories(*dir_ / "www/bucket");
    // COGs with overviews (64-sample blocks, so that even the 152 x 187 DEM has some).
    for (const auto& [from, to, block] :
         {std::tuple{data("rmnp_dem.tif"), "dem.tif", 64}, std::tuple{data("rmnp_rgb.tif"), "rgb.tif", 64},
          std::tuple{data("longyearbyen_DEM_1995.tif"), "lyb.tif", 256}}) {
      const auto [rc, out] = run_command("gdal_translate -q -of COG -co BLOCKSIZE=" + std::to_string(block) + " " +
                                         q(from) + " " + q(*dir_ / ("www/bucket/" + std::string(to))));
      if (rc != 0) ADD_FAILURE() << "gdal_translate -of COG " << from << ": " << out;
    }
    // The DEM's COG in a zip (deflated, as zip tools make them), and the Azure layout
    // /ACCOUNT/CONTAINER/KEY as a link to the same folder.
    const auto [zrc, zout] =
        run_command("cd " + q(*dir_ / "www/bucket") + " && /usr/bin/python3 -m zipfile -c dem.zip dem.tif");
    if (zrc != 0) ADD_FAILURE() << "python3 -m zipfile: " << zout;
    fs::create_directories(*dir_ / ("www/" + std::string(kAzureAccount)));
    fs::create_directory_symlink("../bucket", *dir_ / ("www/" + std::string(kAzureAccount) + "/bucket"));
    port_ = voxel::test::free_loopback_port();
    std::ofstream(*dir_ / "nginx.conf") << "worker_processes 1;\npid " << prefix << "/nginx.pid;\nerror_log " << prefix
                                        << "/error.log;\nevents { worker_connections 64; }\nhttp {\n"
                                        << voxel::test::nginx_temp_paths(prefix) << "  access_log " << prefix
                                        << "/access.log;\n  server {\n    listen 127.0.0.1:" << port_ << ";\n    root "
                                        << prefix << "/www;\n  }\n}\n";
    nginx_ = new voxel::test::NginxProcess(prefix, *dir_ / "nginx.conf");
    if (!voxel::test::wait_for_port(port_, std::chrono::seconds(10))) ADD_FAILURE() << "nginx did not come up";
  }
  static void TearDownTestSuite() {
    delete nginx_;
    delete dir_;
    nginx_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(nginx_) << "needs Debian's nginx (nginx-light, scripts/deps.sh) at " << voxel::test::kNginx;
    out_.emplace();
  }
  static std::string url(const std::string& key) {
    return "http://127.0.0.1:" + std::to_string(port_) + "/bucket/" + key;
  }
  static std::string local(const std::string& key) { return *dir_ / ("www/bucket/" + key); }
  std::string out(const std::string& name) const { return *out_ / name; }
  // The access log's lines about one key, from this test on.
  static std::vector<std::string> log_lines(const std::string& key) {
    std::ifstream in(*dir_ / "access.log");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      if (line.find("/bucket/" + key + " ") != std::string::npos) lines.push_back(line);
    return lines;
  }
  static void clear_log() { std::ofstream(*dir_ / "access.log", std::ios::trunc); }
  // The GETs of one key in the access log: each must be a ranged read (206), never the whole
  // file (200). Returns their count and bytes.
  static std::pair<int, long long> expect_only_ranged_gets(const std::string& key) {
    const std::regex get(R"re("GET [^"]*" (\d{3}) (\d+))re");
    int gets = 0;
    long long bytes = 0;
    for (const auto& line : log_lines(key)) {
      std::smatch mt;
      if (!std::regex_search(line, mt, get)) continue;
      ++gets;
      EXPECT_EQ(mt[1].str(), "206") << line;
      bytes += std::stoll(mt[2].str());
    }
    EXPECT_GT(gets, 0) << "no GET of " << key << " reached nginx";
    return {gets, bytes};
  }
  // The tiles of the DEM ingested from its local COG, made once for the tests that compare.
  static const std::string& local_dem_tiles() {
    static const std::string tiles = [] {
      voxel::test::TempDir d;
      const auto r = run_voxel("ingest " + q(local("dem.tif")) + " --out " + q(d / "local"));
      EXPECT_EQ(r.status, 0) << r.output;
      return tile_hashes(d / "local");
    }();
    return tiles;
  }
  static constexpr const char* kAzureAccount = "voxelaccount";

  static inline voxel::test::TempDir* dir_ = nullptr;
  static inline voxel::test::NginxProcess* nginx_ = nullptr;
  static inline int port_ = 0;
  std::optional<voxel::test::TempDir> out_;
};

TEST_F(RemoteInputs, VsicurlDemAndImageryIngestToTheSameTilesAsTheLocalFiles) {
  auto r =
      run_voxel("ingest " + q(local("dem.tif")) + " --imagery " + q(local("rgb.tif")) + " --out " + q(out("local")));
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_voxel("ingest " + q("/vsicurl/" + url("dem.tif")) + " --imagery " + q("/vsicurl/" + url("rgb.tif")) +
                " --out " + q(out("remote")) + kBounded);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string local_tiles = tile_hashes(out("local"));
  ASSERT_NE(local_tiles.find("L0/color/0_0.png"), std::string::npos) << local_tiles;
  EXPECT_EQ(tile_hashes(out("remote")), local_tiles);
  // The manifest records where the inputs came from; a remote one has no local hash.
  std::ifstream in(out("remote") + "/manifest.json");
  const auto m = nlohmann::json::parse(in);
  EXPECT_EQ(m["sources"][0]["path"], "/vsicurl/" + url("dem.tif"));
  EXPECT_FALSE(m["sources"][0].contains("sha256"));
}

TEST_F(RemoteInputs, AnHttpUrlIsReadThroughVsicurl) {
  auto r = run_voxel("ingest " + q(local("dem.tif")) + " --out " + q(out("local")));
  ASSERT_EQ(r.status, 0) << r.output;
  clear_log();
  r = run_voxel("ingest " + q(url("dem.tif")) + " --out " + q(out("url")) + kBounded);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("url")), tile_hashes(out("local")));
  EXPECT_FALSE(log_lines("dem.tif").empty()) << "no request reached nginx";
}

TEST_F(RemoteInputs, VsiS3ThroughAnS3EndpointIngestsTheSameTiles) {
  auto r = run_voxel("ingest " + q(local("dem.tif")) + " --out " + q(out("local")));
  ASSERT_EQ(r.status, 0) << r.output;
  clear_log();
  r = run_voxel("ingest /vsis3/bucket/dem.tif --out " + q(out("s3")) + kBounded +
                " --config AWS_S3_ENDPOINT 127.0.0.1:" + std::to_string(port_) +
                " --config AWS_NO_SIGN_REQUEST YES --config AWS_HTTPS NO --config AWS_VIRTUAL_HOSTING FALSE");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("s3")), tile_hashes(out("local")));
  EXPECT_FALSE(log_lines("dem.tif").empty()) << "no request reached nginx";
}

// GDAL's own zip reader: a local archive and one read through /vsicurl/ with byte ranges.
TEST_F(RemoteInputs, VsizipLocalAndOverVsicurlIngestTheSameTiles) {
  auto r = run_voxel("ingest " + q("/vsizip/" + local("dem.zip") + "/dem.tif") + " --out " + q(out("zip")));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("zip")), local_dem_tiles());
  clear_log();
  r = run_voxel("ingest " + q("/vsizip//vsicurl/" + url("dem.zip") + "/dem.tif") + " --out " + q(out("zip_remote")) +
                kBounded);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("zip_remote")), local_dem_tiles());
  expect_only_ranged_gets("dem.zip");
}

// Google Cloud Storage's API as GDAL 3.6 reads it: CPL_GS_ENDPOINT + BUCKET/KEY, unsigned.
TEST_F(RemoteInputs, VsigsThroughAGsEndpointIngestsTheSameTiles) {
  clear_log();
  const auto r = run_voxel("ingest /vsigs/bucket/dem.tif --out " + q(out("gs")) + kBounded +
                           " --config CPL_GS_ENDPOINT http://127.0.0.1:" + std::to_string(port_) +
                           "/ --config GS_NO_SIGN_REQUEST YES");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("gs")), local_dem_tiles());
  expect_only_ranged_gets("dem.tif");
}

// Azure Blob Storage both ways GDAL 3.6 takes an endpoint: unsigned with the account and
// CPL_AZURE_ENDPOINT, and a connection string whose BlobEndpoint is nginx (its AccountKey is
// made up: GDAL signs with it, nginx ignores the signature). Both read ENDPOINT/CONTAINER/KEY.
TEST_F(RemoteInputs, VsiazThroughABlobEndpointIngestsTheSameTiles) {
  const std::string endpoint = "http://127.0.0.1:" + std::to_string(port_) + "/" + kAzureAccount;
  clear_log();
  auto r =
      run_voxel("ingest /vsiaz/bucket/dem.tif --out " + q(out("az")) + kBounded + " --config CPL_AZURE_ENDPOINT " +
                endpoint + " --config AZURE_STORAGE_ACCOUNT " + kAzureAccount + " --config AZURE_NO_SIGN_REQUEST YES");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("az")), local_dem_tiles());
  expect_only_ranged_gets("dem.tif");
  const auto lines = log_lines("dem.tif");
  EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find(std::string("/") + kAzureAccount + "/bucket/") != std::string::npos;
  })) << "no request went to the account's path";

  clear_log();
  const std::string connection = "DefaultEndpointsProtocol=http;AccountName=" + std::string(kAzureAccount) +
                                 ";AccountKey=bm90LWEta2V5LWp1c3QtYS10ZXN0;BlobEndpoint=" + endpoint;
  r = run_voxel("ingest /vsiaz/bucket/dem.tif --out " + q(out("az_cs")) + kBounded +
                " --config AZURE_STORAGE_CONNECTION_STRING " + q(connection));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(tile_hashes(out("az_cs")), local_dem_tiles());
  expect_only_ranged_gets("dem.tif");
}

// A coarse --resolution lets GDAL's warper read the COG's overview: only byte ranges of it are
// fetched (206), never the whole file (200), and far fewer bytes than the file holds.
TEST_F(RemoteInputs, ACoarseResolutionReadsRangesOfTheOverviewNotTheWholeFile) {
  clear_log();
  auto r = run_voxel("ingest " + q(url("lyb.tif")) + " --resolution 80 --out " + q(out("coarse")) + kBounded);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto [gets, bytes] = expect_only_ranged_gets("lyb.tif");
  const auto size = static_cast<long long>(fs::file_size(local("lyb.tif")));
  // The 333 x 246 overview is 1/16 of the samples; allow for the header and block edges.
  EXPECT_LT(bytes, size / 4) << gets << " GETs, " << bytes << " of " << size << " bytes";
}

TEST_F(RemoteInputs, AMissingRemoteFileIsAnErrorNamingItAndGdalsMessage) {
  const std::string missing = url("missing.tif");
  auto r = run_voxel("ingest " + q(missing) + " --out " + q(out("ds")) + kBounded);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("404"), std::string::npos) << r.output;
  expect_nothing_written(out("ds"));
  r = run_voxel("ingest " + q(local("dem.tif")) + " --imagery " + q("/vsicurl/" + missing) + " --out " + q(out("ds")) +
                kBounded);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  expect_nothing_written(out("ds"));
}

TEST_F(RemoteInputs, AnUnreachableServerIsAnErrorNamingThePath) {
  const std::string nowhere = "http://127.0.0.1:" + std::to_string(voxel::test::free_loopback_port()) + "/dem.tif";
  auto r = run_voxel("ingest " + q(nowhere) + " --out " + q(out("ds")) + kBounded);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(nowhere), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GDAL:"), std::string::npos) << r.output;
  expect_nothing_written(out("ds"));
}

// A server that answers the file's first bytes (GDAL reads the header from them) and then drops
// every connection half way through the body.
class DroppingServer {
 public:
  explicit DroppingServer(std::string file) : file_(std::move(file)) {
    std::ifstream in(file_, std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), {});
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    listen(fd_, 16);
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~DroppingServer() {
    stop_ = true;
    thread_.join();
    close(fd_);
  }
  int port() const { return port_; }
  int dropped() const { return dropped_; }

 private:
  void serve() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      const int c = accept(fd_, nullptr, nullptr);
      if (c < 0) continue;
      answer(c);
      close(c);
    }
  }
  void answer(int c) {
    std::string request;
    char buf[4096];
    while (request.find("\r\n\r\n") == std::string::npos) {
      pollfd p{c, POLLIN, 0};
      if (poll(&p, 1, 2000) <= 0) return;
      const ssize_t n = recv(c, buf, sizeof buf, 0);
      if (n <= 0) return;
      request.append(buf, std::size_t(n));
    }
    // Only the file itself exists (GDAL also probes for side-car files and folder listings).
    if (request.find(" /" + fs::path(file_).filename().string() + " ") == std::string::npos) {
      const std::string none = "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n";
      send(c, none.data(), none.size(), MSG_NOSIGNAL);
      return;
    }
    const std::size_t size = bytes_.size();
    std::size_t first = 0, last = size - 1;
    std::smatch m;
    const bool ranged = std::regex_search(request, m, std::regex(R"(Range: bytes=(\d+)-(\d+))", std::regex::icase));
    if (ranged) {
      first = std::stoul(m[1].str());
      last = std::min<std::size_t>(std::stoul(m[2].str()), size - 1);
    }
    const std::size_t length = last - first + 1;
    std::string head = std::string(ranged ? "HTTP/1.1 206 Partial Content\r\n" : "HTTP/1.1 200 OK\r\n") +
                       "Accept-Ranges: bytes\r\nConnection: close\r\nContent-Length: " +
                       std::to_string(request.rfind("HEAD", 0) == 0 ? size : length) + "\r\n";
    if (ranged)
      head += "Content-Range: bytes " + std::to_string(first) + "-" + std::to_string(last) + "/" +
              std::to_string(size) + "\r\n";
    head += "\r\n";
    send(c, head.data(), head.size(), MSG_NOSIGNAL);
    if (request.rfind("HEAD", 0) == 0) return;
    // The header's first range is whole; any later body is cut at half.
    const std::size_t sent = first == 0 ? length : length / 2;
    if (sent < length) ++dropped_;
    send(c, bytes_.data() + first, sent, MSG_NOSIGNAL);
  }
  std::string file_;
  std::vector<char> bytes_;
  int fd_ = -1, port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> dropped_{0};
  std::thread thread_;
};

TEST_F(RemoteInputs, AServerThatDropsTheConnectionHalfWayGivesAClearErrorAndNoDataset) {
  DroppingServer server(local("lyb.tif"));
  const std::string dem = "http://127.0.0.1:" + std::to_string(server.port()) + "/lyb.tif";
  auto r = run_voxel("ingest " + q(dem) + " --out " + q(out("ds")) + kBounded);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_GT(server.dropped(), 0) << "the server never cut a body; the test proves nothing";
  EXPECT_NE(r.output.find(dem + ": cannot be read"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GDAL:"), std::string::npos) << r.output;
  expect_nothing_written(out("ds"));
}

TEST_F(RemoteInputs, AConfigOptionWithoutAValueIsRefused) {
  auto r = run_voxel("ingest " + q(url("dem.tif")) + " --out " + q(out("ds")) + " --config GDAL_HTTP_TIMEOUT");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--config"), std::string::npos) << r.output;
  expect_nothing_written(out("ds"));
}

}  // namespace
