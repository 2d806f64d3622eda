// The reproduction of a connection-lifecycle bug found by an outside client: Hello, a
// cold RegionRequest and a Cancel right behind it in one write, read until the
// cancelled RegionComplete, close. The server used to keep about half of such
// connections in CLOSE-WAIT forever (the cancelled jobs came back after the client's
// FIN and nothing looked at the connection again), and once the idle timeout had
// passed their timers re-armed in the past and spun the I/O threads.
#include <thread>

#include <gtest/gtest.h>

#include "tests/lifecycle/lifecycle_fixture.h"
#include "tests/lifecycle/process_probe.h"

namespace cave::test {
namespace {

constexpr int kConnections = 12;

TEST(CancelCloseTest, CancelledConnectionsAreClosedAndTheServerGoesIdle) {
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start({"--threads", "2", "--config", WriteConfig()}, &error)) << error;
  const int baseline_fds = CountOpenFds(server.pid());
  ASSERT_GT(baseline_fds, 0);

  pb::WorldInfo info;
  {
    RawConnection probe;
    ASSERT_TRUE(Handshake(&probe, server.port(), &info, &error)) << error;
  }
  const glm::dvec3 spawn = ToVec(info.spawn());
  const double chunk = info.voxel_size() * info.chunk_size();
  for (int i = 0; i < kConnections; ++i) {
    // Twelve disjoint cold boxes of 3 x 3 x 3 chunks around the spawn chamber.
    const glm::dvec3 lo =
        spawn + chunk * glm::dvec3(3 * (i % 3) - 4, 3 * (i / 3 % 2) - 6, 3 * (i / 6) - 3) + 0.5;
    const glm::dvec3 hi = lo + 3 * chunk - 1.0;
    RawConnection c;
    ASSERT_TRUE(c.Connect(server.port(), &error)) << error;
    const uint32_t id = 7;
    ASSERT_TRUE(c.SendBytes(RawConnection::Frame(HelloMessage()) +
                                RawConnection::Frame(BoxMessage(id, lo, hi)) +
                                RawConnection::Frame(CancelMessage(id)),
                            kReceiveTimeout));
    bool cancelled = false;
    for (pb::ServerMessage m; !cancelled;) {
      ASSERT_EQ(c.Receive(&m, kReceiveTimeout), RawConnection::Status::kOk) << "connection " << i;
      ASSERT_FALSE(m.has_error()) << m.ShortDebugString();
      if (m.has_complete()) {
        EXPECT_EQ(m.complete().request_id(), id);
        EXPECT_TRUE(m.complete().cancelled());
        cancelled = true;
      }
    }
    c.Close();
  }

  // The cancelled jobs finish within a second or two; then nothing may be left.
  const Leftovers left = WaitForCleanup(server.pid(), baseline_fds, milliseconds(15000));
  EXPECT_EQ(left.close_wait, 0);
  // At most the baseline: a leak shows as more; the baseline, taken just after start-up,
  // may still hold a descriptor the server closes later (seen under ASan).
  EXPECT_LE(left.fds, baseline_fds);
  // Past one idle timeout the server has no reason to run at all: a few timer wake-ups
  // cost microseconds, a spinning thread a whole core.
  std::this_thread::sleep_for(milliseconds(kIdleTimeoutMs + 500));
  EXPECT_LT(CpuOver(server.pid(), milliseconds(2000)), 0.1);
  const ServerProcess::Stopped stopped = server.Stop();
  EXPECT_EQ(stopped.exit_code, 0);
  EXPECT_EQ(stopped.stats["connections_accepted"], kConnections + 1);
}

}  // namespace
}  // namespace cave::test
