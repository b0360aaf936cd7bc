// pmc serve's HTTP layer on a real loopback socket: the router over a generated archive behind
// the Beast server, checked on the wire (range edge cases, conditionals, caching headers, the
// API, static files, path checks and the server's limits).

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "http_client.hpp"
#include "json_reader.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/paths.hpp"
#include "serve/http_server.hpp"
#include "serve/router.hpp"
#include "temp_dir.hpp"

namespace pmc::test {
namespace {

using namespace std::chrono_literals;
namespace serve = cli::serve;

// A server running on its own thread until the object goes.
class RunningServer {
  public:
    RunningServer(std::unique_ptr<serve::HttpServer> server) : m_server(std::move(server)) {
        m_thread = std::thread([this] { m_server->run(serve::StopSignals::ignore); });
    }
    ~RunningServer() { stop(); }
    void stop() {
        if (m_thread.joinable()) {
            m_server->stop();
            m_thread.join();
        }
    }
    std::uint16_t port() const { return m_server->port(); }

  private:
    std::unique_ptr<serve::HttpServer> m_server;
    std::thread m_thread;
};

class ServeHttp : public TempDirTest {
  protected:
    void SetUp() override {
        archive_mesh("shapes/sphere", io::synthetic::bumpy_sphere(3, 7));
        archive_mesh("shapes/torus", io::synthetic::quad_torus(24, 12));
        const auto viewer = temp_path() / "viewer";
        std::filesystem::create_directories(viewer / "sub");
        temp_dir().write_file("viewer/index.html", "<!doctype html><title>v</title>");
        temp_dir().write_file("viewer/app.js", "console.log(1);");
        temp_dir().write_file("viewer/.hidden", "HIDDEN-CONTENT");
        temp_dir().write_file("viewer/sub/inner.js", "INNER-CONTENT");
        temp_dir().write_file("outside.txt", "OUTSIDE-CONTENT");
        m_server = start({});
        auto archive = open();
        auto entry = archive.catalog.find("shapes/sphere");
        ASSERT_TRUE(entry.ok());
        m_sphere = *entry;
        m_stream = read_bytes(archive.store.path_of(m_sphere.stream->location));
        m_url = "/streams/" + m_sphere.stream->location;
        m_etag = "\"" + m_sphere.stream->location.substr(0, 32) + "\"";
    }

    storage::Archive open() {
        auto archive =
            storage::open_archive({temp_path() / "catalog.sqlite", temp_path() / "streams"},
                                  storage::ArchiveAccess::write);
        EXPECT_TRUE(archive.ok()) << archive.error().message;
        return std::move(*archive);
    }

    void archive_mesh(const std::string& name, const Mesh& mesh) {
        const auto file = temp_path() / (std::to_string(m_meshes++) + ".off");
        ASSERT_TRUE(io::write_mesh_file(mesh, file).ok());
        storage::Archive archive = open();
        storage::Archiver archiver(archive.catalog, archive.store);
        storage::ArchiveRequest request;
        request.source = file;
        request.name = name;
        request.draco_baseline = false;
        const auto outcome = archiver.commit(storage::prepare_archive(request));
        ASSERT_TRUE(outcome.ok());
        ASSERT_EQ(outcome->status, storage::EntryStatus::archived)
            << (outcome->error ? outcome->error->message : "");
    }

    static std::string read_bytes(const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

    std::unique_ptr<RunningServer> start(serve::ServerLimits limits) {
        auto archive = open();
        auto files = serve::StaticFiles::load(temp_path() / "viewer");
        EXPECT_TRUE(files.ok());
        auto router = std::make_shared<serve::Router>(std::move(archive.catalog),
                                                      std::move(archive.store), std::move(*files));
        serve::ServerOptions options;
        options.port = 0;
        options.limits = limits;
        auto server = serve::HttpServer::listen(
            options, [router](const serve::HttpRequest& r) { return router->handle(r); });
        EXPECT_TRUE(server.ok());
        return std::make_unique<RunningServer>(std::move(*server));
    }

    WireResponse get(std::string_view target, const std::vector<std::string>& headers = {},
                     std::string_view method = "GET") {
        return exchange(m_server->port(), get_request(target, headers, method));
    }

    std::string total() const { return std::to_string(m_stream.size()); }

    int m_meshes = 0;
    std::unique_ptr<RunningServer> m_server;
    storage::CatalogEntry m_sphere;
    std::string m_stream, m_url, m_etag;
};

TEST_F(ServeHttp, WholeStreamWithStrongETagAndImmutableCaching) {
    const WireResponse response = get(m_url);
    EXPECT_EQ(response.status, 200);
    EXPECT_EQ(response.body, m_stream);
    EXPECT_EQ(response.header("content-length"), total());
    EXPECT_EQ(response.header("etag"), m_etag);
    EXPECT_EQ(response.header("cache-control"), "public, max-age=31536000, immutable");
    EXPECT_EQ(response.header("accept-ranges"), "bytes");
    EXPECT_EQ(response.header("content-type"), "application/octet-stream");
}

TEST_F(ServeHttp, SingleRangesClosedOpenEndedSuffixAndClipped) {
    const std::uint64_t n = m_stream.size();
    struct Case {
        std::string range;
        std::uint64_t first, last;
    };
    for (const Case& c :
         {Case{"bytes=0-15", 0, 15}, Case{"bytes=10-", 10, n - 1}, Case{"bytes=-20", n - 20, n - 1},
          Case{"bytes=-999999999", 0, n - 1}, Case{"bytes=5-999999999", 5, n - 1}}) {
        const WireResponse response = get(m_url, {"Range: " + c.range});
        EXPECT_EQ(response.status, 206) << c.range;
        EXPECT_EQ(response.header("content-range"), "bytes " + std::to_string(c.first) + "-" +
                                                        std::to_string(c.last) + "/" + total());
        EXPECT_EQ(response.body, m_stream.substr(c.first, c.last - c.first + 1)) << c.range;
        EXPECT_EQ(response.header("content-length"), std::to_string(c.last - c.first + 1));
        EXPECT_EQ(response.header("etag"), m_etag);
    }
}

TEST_F(ServeHttp, UnsatisfiableRangesAnswer416WithTheLength) {
    for (const std::string& range :
         std::vector<std::string>{"bytes=" + total() + "-", "bytes=-0", "bytes=99999999-"}) {
        const WireResponse response = get(m_url, {"Range: " + range});
        EXPECT_EQ(response.status, 416) << range;
        EXPECT_EQ(response.header("content-range"), "bytes */" + total());
        EXPECT_TRUE(response.body.empty());
    }
}

TEST_F(ServeHttp, MalformedOrForeignRangesAreIgnored) {
    for (const char* range : {"bytes=abc", "bytes=9-3", "items=0-5", "bytes="}) {
        const WireResponse response = get(m_url, {std::string("Range: ") + range});
        EXPECT_EQ(response.status, 200) << range;
        EXPECT_EQ(response.body, m_stream);
    }
}

TEST_F(ServeHttp, SeveralRangesComeAsMultipartByteranges) {
    const WireResponse response = get(m_url, {"Range: bytes=40-49, 0-9,-5"});
    ASSERT_EQ(response.status, 206);
    const std::string type = response.header("content-type");
    ASSERT_TRUE(type.starts_with("multipart/byteranges; boundary=")) << type;
    const std::string boundary = type.substr(type.find('=') + 1);
    const std::uint64_t n = m_stream.size();
    std::string expected;
    for (const auto& [first, last] :
         std::vector<std::pair<std::uint64_t, std::uint64_t>>{{0, 9}, {40, 49}, {n - 5, n - 1}}) {
        expected += "--" + boundary + "\r\nContent-Type: application/octet-stream\r\n" +
                    "Content-Range: bytes " + std::to_string(first) + "-" + std::to_string(last) +
                    "/" + total() + "\r\n\r\n" + m_stream.substr(first, last - first + 1) + "\r\n";
    }
    expected += "--" + boundary + "--\r\n";
    EXPECT_EQ(response.body, expected);
    EXPECT_EQ(response.header("content-length"), std::to_string(expected.size()));
}

TEST_F(ServeHttp, OverlappingRangesMergeIntoOnePart) {
    const WireResponse response = get(m_url, {"Range: bytes=0-9,5-14,15-19"});
    EXPECT_EQ(response.status, 206);
    EXPECT_EQ(response.header("content-range"), "bytes 0-19/" + total());
    EXPECT_EQ(response.body, m_stream.substr(0, 20));
}

TEST_F(ServeHttp, IfRangeHonoursTheRangeOnlyForThisETag) {
    EXPECT_EQ(get(m_url, {"Range: bytes=0-3", "If-Range: " + m_etag}).status, 206);
    EXPECT_EQ(get(m_url, {"Range: bytes=0-3", "If-Range: \"other\""}).body, m_stream);
    EXPECT_EQ(get(m_url, {"Range: bytes=0-3", "If-Range: W/" + m_etag}).status, 200);
    EXPECT_EQ(get(m_url, {"Range: bytes=0-3", "If-Range: Tue, 01 Jan 2030 00:00:00 GMT"}).status,
              200);
}

TEST_F(ServeHttp, ConditionalRequests) {
    const WireResponse cached = get(m_url, {"If-None-Match: \"x\", W/" + m_etag});
    EXPECT_EQ(cached.status, 304);
    EXPECT_TRUE(cached.body.empty());
    EXPECT_FALSE(cached.has("content-length"));
    EXPECT_EQ(cached.header("etag"), m_etag);
    EXPECT_EQ(get(m_url, {"If-None-Match: \"other\""}).status, 200);
    EXPECT_EQ(get(m_url, {"If-Match: \"other\""}).status, 412);
    EXPECT_EQ(get(m_url, {"If-Match: " + m_etag, "Range: bytes=0-0"}).status, 206);
}

TEST_F(ServeHttp, HeadHasTheHeadersOfGetAndNoBodyAndIgnoresRange) {
    const WireResponse head = get(m_url, {"Range: bytes=0-9"}, "HEAD");
    EXPECT_EQ(head.status, 200);
    EXPECT_EQ(head.header("content-length"), total());
    EXPECT_EQ(head.header("etag"), m_etag);
    EXPECT_TRUE(head.body.empty());
    const WireResponse api = get("/api/models", {}, "HEAD");
    EXPECT_EQ(api.status, 200);
    EXPECT_GT(std::stoull(api.header("content-length")), 0u);
    EXPECT_TRUE(api.body.empty());
}

TEST_F(ServeHttp, NoPathOutsideTheStoreOrTheViewerIsServed) {
    for (const char* target :
         {"/streams/../catalog.sqlite", "/streams/%2e%2e/catalog.sqlite", "/../outside.txt",
          "/%2e%2e/outside.txt", "/viewer/../outside.txt", "/.hidden", "/sub/inner.js",
          "/sub%2finner.js", "/streams/00000000000000000000000000000000.pmc", "/streams/",
          "/index.html%00", "/catalog.sqlite", "/streams/ABC.pmc"}) {
        const WireResponse response = get(target);
        EXPECT_EQ(response.status, 404) << target;
        EXPECT_EQ(response.body.find("-CONTENT"), std::string::npos) << target;
    }
    EXPECT_EQ(get("http://example.org/").status, 400);
}

TEST_F(ServeHttp, ViewerFilesWithTypesAndRevalidation) {
    const WireResponse index = get("/");
    EXPECT_EQ(index.status, 200);
    EXPECT_EQ(index.body, "<!doctype html><title>v</title>");
    EXPECT_EQ(index.header("content-type"), "text/html; charset=utf-8");
    EXPECT_TRUE(index.has("content-security-policy"));
    EXPECT_EQ(index.header("x-content-type-options"), "nosniff");
    const WireResponse script = get("/app.js");
    EXPECT_EQ(script.header("content-type"), "text/javascript; charset=utf-8");
    EXPECT_EQ(get("/app.js", {"If-None-Match: " + script.header("etag")}).status, 304);
}

TEST_F(ServeHttp, ModelListWithPaging) {
    const auto all = parse_json(get("/api/models").body);
    ASSERT_TRUE(all.value) << all.error;
    const JsonValue& page = *all.value;
    EXPECT_EQ(page["total"].as_uint(), 2u);
    ASSERT_EQ(page["models"].as_array().size(), 2u);
    EXPECT_EQ(page["models"][0]["name"].as_string(), "shapes/sphere");
    EXPECT_EQ(page["models"][1]["name"].as_string(), "shapes/torus");
    EXPECT_EQ(page["models"][0]["bytes"].as_uint(), m_stream.size());

    const auto second = parse_json(get("/api/models?offset=1&limit=1").body);
    ASSERT_TRUE(second.value);
    ASSERT_EQ((*second.value)["models"].as_array().size(), 1u);
    EXPECT_EQ((*second.value)["models"][0]["name"].as_string(), "shapes/torus");
    EXPECT_EQ((*second.value)["total"].as_uint(), 2u);
    EXPECT_TRUE((*parse_json(get("/api/models?offset=9").body).value)["models"].as_array().empty());
    for (const char* bad :
         {"/api/models?limit=0", "/api/models?limit=1001", "/api/models?offset=-1",
          "/api/models?limit=x", "/api/models?limit=%zz"}) {
        const WireResponse response = get(bad);
        EXPECT_EQ(response.status, 400) << bad;
        EXPECT_TRUE(parse_json(response.body).value->has("error"));
    }
}

TEST_F(ServeHttp, ModelWithItsLodTableAndStreamUrl) {
    const WireResponse response = get("/api/models/shapes%2Fsphere");
    ASSERT_EQ(response.status, 200);
    const auto parsed = parse_json(response.body);
    ASSERT_TRUE(parsed.value) << parsed.error;
    const JsonValue& model = *parsed.value;
    EXPECT_EQ(model["stream_url"].as_string(), m_url);
    ASSERT_EQ(model["lods"].as_array().size(), m_sphere.lods.size());
    for (std::size_t i = 0; i < m_sphere.lods.size(); ++i) {
        EXPECT_EQ(model["lods"][i]["bytes"].as_uint(), m_sphere.lods[i].byte_end);
        EXPECT_EQ(model["lods"][i]["faces"].as_uint(), m_sphere.lods[i].faces);
    }
    EXPECT_EQ(get("/api/models/shapes/sphere").status, 200);
    EXPECT_EQ(get("/api/models/torus").status, 200);  // a unique suffix, as pmc show finds it
    const WireResponse missing = get("/api/models/nothing");
    EXPECT_EQ(missing.status, 404);
    EXPECT_TRUE(parse_json(missing.body).value->has("error"));
    EXPECT_EQ(get("/api/models/%00").status, 400);
    EXPECT_EQ(get("/api/other").status, 404);
}

TEST_F(ServeHttp, OnlyGetAndHeadAreServed) {
    const WireResponse response =
        exchange(m_server->port(), "DELETE / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(response.status, 405);
    EXPECT_EQ(response.header("allow"), "GET, HEAD");
}

TEST_F(ServeHttp, OversizedHeadersBodiesAndGarbageAreRefused) {
    EXPECT_EQ(get("/", {"X-Big: " + std::string(10000, 'a')}).status, 431);
    EXPECT_EQ(get("/" + std::string(9000, 'a')).status, 431);
    EXPECT_EQ(
        exchange(m_server->port(), "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello")
            .status,
        413);
    EXPECT_EQ(exchange(m_server->port(), "NOT HTTP AT ALL\r\n\r\n").status, 400);
}

TEST_F(ServeHttp, KeepAliveAnswersPipelinedRequestsInOrder) {
    Connection connection(m_server->port());
    connection.send("GET " + m_url + " HTTP/1.1\r\nHost: x\r\nRange: bytes=0-3\r\n\r\n" +
                    get_request(m_url, {"Range: bytes=4-7"}));
    const std::string wire = connection.read_until_closed();
    const std::size_t second = wire.find("HTTP/1.1", 1);
    ASSERT_NE(second, std::string::npos);
    EXPECT_EQ(parse_response(wire.substr(0, second)).body, m_stream.substr(0, 4));
    EXPECT_EQ(parse_response(wire.substr(second)).body, m_stream.substr(4, 4));
}

TEST_F(ServeHttp, ConnectionsBeyondTheLimitAre503AndSilentOnesTimeOut) {
    serve::ServerLimits limits;
    limits.max_connections = 2;
    limits.request_timeout = 300ms;
    auto server = start(limits);
    Connection first(server->port()), second(server->port());
    std::this_thread::sleep_for(50ms);  // both accepted before the third arrives
    const WireResponse refused = parse_response(Connection(server->port()).read_until_closed());
    EXPECT_EQ(refused.status, 503);
    EXPECT_TRUE(first.closed_within(3s));  // it sent nothing within request_timeout
    EXPECT_TRUE(second.closed_within(3s));
    EXPECT_EQ(exchange(server->port(), get_request("/")).status, 200);  // slots are free again
}

TEST_F(ServeHttp, StopClosesIdleConnectionsAndReturns) {
    auto server = start({});
    Connection idle(server->port());
    idle.send("GET / HTTP/1.1\r\nHost: x\r\n\r\n");  // keep-alive: stays open after the answer
    std::this_thread::sleep_for(100ms);
    const auto started = std::chrono::steady_clock::now();
    server->stop();
    EXPECT_LT(std::chrono::steady_clock::now() - started, 2500ms);
    EXPECT_TRUE(idle.closed_within(1s));
}

}  // namespace
}  // namespace pmc::test
