// docker/ read as data: the Kubernetes probes, the pod's scrape annotations, the
// compose and image health checks and the Prometheus scrape configuration all name
// the HTTP port the server is told to listen on and paths that the real cave-server
// answers with 200; the Grafana dashboard's queries name only metrics a real scrape
// contains, through the provisioned data source. promtool (Debian's prometheus,
// scripts/install-deps.sh) checks docker/prometheus.yml; without it the test fails.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "tests/client/http_get.h"
#include "tests/client/server_process.h"

namespace cave::test {
namespace {

const std::string kDocker = CAVE_DOCKER_DIR;

// The value after `flag` in `args`, or "".
std::string FlagValue(const std::vector<std::string>& args, const std::string& flag) {
  const auto it = std::find(args.begin(), args.end(), flag);
  return it != args.end() && it + 1 != args.end() ? *(it + 1) : "";
}

std::vector<std::string> Strings(const YAML::Node& node) {
  std::vector<std::string> out;
  for (const auto& n : node) out.push_back(n.as<std::string>());
  return out;
}

// "http://127.0.0.1:PORT/PATH" -> {PORT, /PATH}; {"", ""} if not that shape.
std::pair<std::string, std::string> LocalUrl(const std::string& url) {
  std::smatch m;
  static const std::regex re(R"(^http://127\.0\.0\.1:([0-9]+)(/[^ ?#]*)$)");
  if (!std::regex_match(url, m, re)) return {"", ""};
  return {m[1], m[2]};
}

// What the files say; every path is checked against the real server at the end.
struct Expectations {
  std::string http_port;        // the one --http-port every file must agree on
  std::set<std::string> paths;  // HTTP paths the files point at
};

void CheckDeployment(Expectations* e) {
  const YAML::Node d = YAML::LoadFile(kDocker + "/k8s/deployment.yaml");
  const YAML::Node pod = d["spec"]["template"];
  const YAML::Node c = pod["spec"]["containers"][0];
  const std::vector<std::string> args = Strings(c["args"]);
  e->http_port = FlagValue(args, "--http-port");
  ASSERT_FALSE(e->http_port.empty()) << "the container does not start the HTTP listener";
  EXPECT_EQ(FlagValue(args, "--http-host"), "0.0.0.0") << "probes come from the node, not lo";
  std::string named;
  for (const auto& port : c["ports"]) {
    if (port["containerPort"].as<std::string>() == e->http_port)
      named = port["name"].as<std::string>();
  }
  ASSERT_FALSE(named.empty()) << "no container port " << e->http_port;
  for (const char* probe : {"startupProbe", "readinessProbe", "livenessProbe"}) {
    const YAML::Node p = c[probe];
    ASSERT_TRUE(p && p["httpGet"]) << probe << " is not an httpGet probe";
    EXPECT_FALSE(p["exec"]) << probe;
    const std::string port = p["httpGet"]["port"].as<std::string>();
    EXPECT_TRUE(port == named || port == e->http_port) << probe << " asks port " << port;
    e->paths.insert(p["httpGet"]["path"].as<std::string>());
  }
  EXPECT_EQ(c["readinessProbe"]["httpGet"]["path"].as<std::string>(), "/readyz");
  EXPECT_EQ(c["livenessProbe"]["httpGet"]["path"].as<std::string>(), "/healthz");
  const YAML::Node a = pod["metadata"]["annotations"];
  ASSERT_TRUE(a) << "no scrape annotations on the pod";
  EXPECT_EQ(a["prometheus.io/scrape"].as<std::string>(), "true");
  EXPECT_EQ(a["prometheus.io/port"].as<std::string>(), e->http_port);
  e->paths.insert(a["prometheus.io/path"].as<std::string>());
}

void CheckCompose(Expectations* e) {
  const YAML::Node services = YAML::LoadFile(kDocker + "/compose.yaml")["services"];
  const YAML::Node server = services["cave-server"];
  EXPECT_EQ(FlagValue(Strings(server["command"]), "--http-port"), e->http_port);
  const std::vector<std::string> expose = Strings(server["expose"]);
  EXPECT_NE(std::find(expose.begin(), expose.end(), e->http_port), expose.end());
  const std::vector<std::string> test = Strings(server["healthcheck"]["test"]);
  ASSERT_FALSE(test.empty());
  EXPECT_EQ(test[0], "CMD");
  const auto url = std::find_if(test.begin(), test.end(),
                                [](const std::string& s) { return s.rfind("http://", 0) == 0; });
  ASSERT_NE(url, test.end()) << "the compose health check asks no URL";
  const auto [port, path] = LocalUrl(*url);
  EXPECT_EQ(port, e->http_port) << *url;
  e->paths.insert(path);
  // Prometheus and Grafana, with their files from this directory.
  const std::vector<std::string> prom = Strings(services["prometheus"]["volumes"]);
  EXPECT_NE(
      std::find(prom.begin(), prom.end(), "./prometheus.yml:/etc/prometheus/prometheus.yml:ro"),
      prom.end());
  const std::vector<std::string> graf = Strings(services["grafana"]["volumes"]);
  for (const char* mount : {"./grafana/provisioning:/etc/grafana/provisioning:ro",
                            "./grafana/dashboards:/var/lib/grafana/dashboards:ro"}) {
    EXPECT_NE(std::find(graf.begin(), graf.end(), mount), graf.end()) << mount;
  }
}

void CheckDockerfile(Expectations* e) {
  const std::string text = ReadFile(kDocker + "/Dockerfile");
  EXPECT_NE(text.find("\"--http-port\", \"" + e->http_port + "\""), std::string::npos);
  EXPECT_NE(text.find("libcivetweb1"), std::string::npos) << "the runtime lacks civetweb";
  EXPECT_NE(text.find(" curl"), std::string::npos) << "the health check needs curl";
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(text, m, std::regex(R"re(HEALTHCHECK[^\n]*\\\n[^\n]*"(http://[^"]+)")re")))
      << "no HTTP HEALTHCHECK";
  const auto [port, path] = LocalUrl(m[1]);
  EXPECT_EQ(port, e->http_port) << m[1];
  e->paths.insert(path);
}

void CheckPrometheusConfig(Expectations* e) {
  const std::string file = kDocker + "/prometheus.yml";
  const YAML::Node job = YAML::LoadFile(file)["scrape_configs"][0];
  EXPECT_EQ(job["dns_sd_configs"][0]["port"].as<std::string>(), e->http_port);
  const std::vector<std::string> names = Strings(job["dns_sd_configs"][0]["names"]);
  EXPECT_EQ(names, std::vector<std::string>{"cave-server"}) << "the compose service's name";
  e->paths.insert(job["metrics_path"].as<std::string>());
  ASSERT_EQ(::access("/usr/bin/promtool", X_OK), 0)
      << "promtool is missing: run scripts/install-deps.sh (Debian package prometheus)";
  const ProgramResult check = RunProgram({"/usr/bin/promtool", "check", "config", file},
                                         milliseconds(30000), TestFile("promtool.err"));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

// The metric names (cave_...) the dashboard's queries use.
std::set<std::string> DashboardMetrics() {
  const nlohmann::json d =
      nlohmann::json::parse(ReadFile(kDocker + "/grafana/dashboards/cave.json"), nullptr, false);
  EXPECT_TRUE(d.is_object());
  std::set<std::string> names;
  static const std::regex metric(R"(cave_[a-z0-9_]+)");
  for (const auto& panel : d.value("panels", nlohmann::json::array())) {
    EXPECT_EQ(panel["datasource"]["uid"], "prometheus") << panel["title"];
    for (const auto& target : panel["targets"]) {
      const std::string expr = target["expr"];
      for (auto it = std::sregex_iterator(expr.begin(), expr.end(), metric);
           it != std::sregex_iterator(); ++it) {
        names.insert(it->str());
      }
    }
  }
  return names;
}

TEST(Manifests, ProbesScrapesAndDashboardPointAtWhatTheServerServes) {
  Expectations e;
  ASSERT_NO_FATAL_FAILURE(CheckDeployment(&e));
  ASSERT_NO_FATAL_FAILURE(CheckCompose(&e));
  ASSERT_NO_FATAL_FAILURE(CheckDockerfile(&e));
  ASSERT_NO_FATAL_FAILURE(CheckPrometheusConfig(&e));
  EXPECT_EQ(e.paths, (std::set<std::string>{"/healthz", "/readyz", "/metrics"}));
  // The data source the dashboard names is the one provisioned.
  const YAML::Node source =
      YAML::LoadFile(kDocker + "/grafana/provisioning/datasources/prometheus.yaml");
  EXPECT_EQ(source["datasources"][0]["uid"].as<std::string>(), "prometheus");
  EXPECT_EQ(source["datasources"][0]["url"].as<std::string>(), "http://prometheus:9090");
  const YAML::Node boards = YAML::LoadFile(kDocker + "/grafana/provisioning/dashboards/cave.yaml");
  EXPECT_EQ(boards["providers"][0]["options"]["path"].as<std::string>(),
            "/var/lib/grafana/dashboards");

  // The real server answers every path with 200, and its scrape has every metric the
  // dashboard draws.
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "1", "--http-port", "0"}, &error)) << error;
  for (const std::string& path : e.paths) {
    const HttpResponse r = HttpGet(server.http_port(), path);
    EXPECT_EQ(r.status, 200) << path << ": " << r.error << r.body;
  }
  const std::string scrape = HttpGet(server.http_port(), "/metrics").body;
  const std::set<std::string> used = DashboardMetrics();
  EXPECT_GE(used.size(), 15u);
  for (const std::string& name : used) {
    EXPECT_NE(scrape.find("\n" + name), std::string::npos) << name << " is not in a scrape";
  }
  EXPECT_EQ(server.Stop().exit_code, 0);
}

}  // namespace
}  // namespace cave::test
