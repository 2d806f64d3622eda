#include "tests/lifecycle/lifecycle_fixture.h"

#include <fstream>
#include <thread>

#include "tests/lifecycle/process_probe.h"

namespace cave::test {
namespace {

void SetVec(const glm::dvec3& v, pb::Vec3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}

}  // namespace

pb::ClientMessage HelloMessage(const std::string& name) {
  pb::ClientMessage m;
  m.mutable_hello()->set_protocol_version(1);
  m.mutable_hello()->set_client_name(name);
  return m;
}

pb::ClientMessage BoxMessage(uint32_t id, const glm::dvec3& lo, const glm::dvec3& hi) {
  pb::ClientMessage m;
  pb::RegionRequest* r = m.mutable_region();
  r->set_request_id(id);
  SetVec(lo, r->mutable_box()->mutable_min());
  SetVec(hi, r->mutable_box()->mutable_max());
  return m;
}

pb::ClientMessage SphereMessage(uint32_t id, const glm::dvec3& centre, double radius) {
  pb::ClientMessage m;
  pb::RegionRequest* r = m.mutable_region();
  r->set_request_id(id);
  SetVec(centre, r->mutable_sphere()->mutable_centre());
  r->mutable_sphere()->set_radius(radius);
  return m;
}

pb::ClientMessage CancelMessage(uint32_t id) {
  pb::ClientMessage m;
  m.mutable_cancel()->set_request_id(id);
  return m;
}

pb::ClientMessage PingMessage(uint64_t nonce) {
  pb::ClientMessage m;
  m.mutable_ping()->set_nonce(nonce);
  return m;
}

glm::dvec3 ToVec(const pb::Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

std::string WriteConfig(const std::string& extra) {
  const std::string path = TestFile("server.conf");
  std::ofstream f(path);
  f << "idle_timeout_ms = " << kIdleTimeoutMs << "\n" << extra;
  return path;
}

bool Handshake(RawConnection* c, uint16_t port, pb::WorldInfo* info, std::string* error) {
  if (!c->Connect(port, error)) return false;
  if (!c->Send(HelloMessage(), kReceiveTimeout)) {
    *error = "cannot send Hello";
    return false;
  }
  pb::ServerMessage m;
  if (c->Receive(&m, kReceiveTimeout) != RawConnection::Status::kOk || !m.has_world_info()) {
    *error = "no WorldInfo after Hello: " + m.ShortDebugString();
    return false;
  }
  *info = m.world_info();
  return true;
}

Leftovers WaitForCleanup(pid_t pid, int baseline_fds, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  Leftovers l;
  for (;;) {
    l.close_wait = CountTcpSockets(pid, TcpState::kCloseWait);
    l.fds = CountOpenFds(pid);
    if ((l.close_wait == 0 && l.fds <= baseline_fds) || Clock::now() >= deadline) return l;
    std::this_thread::sleep_for(milliseconds(50));
  }
}

double CpuOver(pid_t pid, std::chrono::milliseconds window) {
  const double before = CpuSeconds(pid);
  std::this_thread::sleep_for(window);
  return CpuSeconds(pid) - before;
}

}  // namespace cave::test
