// The HTML job page rendered by a real browser (Debian's chromium, headless). Label `slow`:
// it needs chromium installed and takes a few seconds to start it.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "server_test_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ServicePageSlow, JobPageRendersInHeadlessChromium) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  TempDir dir;
  TestServer srv(dir.file("s.db"));
  auto c = srv.client();
  auto res = c->Post("/v1/jobs", small_job(2).dump(), "application/json");
  ASSERT_TRUE(res);
  std::int64_t id = json::parse(res->body)["id"].get<std::int64_t>();
  ASSERT_TRUE(eventually([&] { return job_state(*c, id) == "succeeded"; }));

  std::string url = "http://127.0.0.1:" + std::to_string(srv.port()) + "/v1/jobs/" +
                    std::to_string(id) + "/page";
  // Loopback only: no background networking, updates, sync or first-run traffic.
  std::string flags = "--headless --no-sandbox --disable-gpu --no-first-run --disable-sync "
                      "--disable-background-networking --disable-component-update "
                      "--disable-default-apps --no-default-browser-check --window-size=1000,900 "
                      "--user-data-dir=" + dir.file("profile");
  std::string png = dir.file("page.png"), dom = dir.file("dom.html");
  std::string shot = "timeout 120 chromium " + flags + " --screenshot=" + png + " " + url +
                     " > " + dir.file("chromium.log") + " 2>&1";
  int rc = std::system(shot.c_str());
  ASSERT_EQ(rc, 0) << read_file(dir.file("chromium.log"));
  std::string image = read_file(png);
  ASSERT_GT(image.size(), 1000u);
  EXPECT_EQ(image.substr(1, 3), "PNG");

  std::string dump = "timeout 120 chromium " + flags + " --dump-dom " + url + " > " + dom +
                     " 2> " + dir.file("chromium2.log");
  ASSERT_EQ(std::system(dump.c_str()), 0) << read_file(dir.file("chromium2.log"));
  std::string rendered = read_file(dom);
  EXPECT_NE(rendered.find(">succeeded<"), std::string::npos) << rendered.substr(0, 2000);
  EXPECT_NE(rendered.find("<svg"), std::string::npos);
  EXPECT_NE(rendered.find("<progress"), std::string::npos);
}

}  // namespace
}  // namespace brisance::server
