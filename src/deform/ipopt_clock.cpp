#include "deform/ipopt_clock.hpp"

#include <IpUtils.hpp>
#include <atomic>
#include <ctime>

namespace bb::deform::ipopt_clock {
namespace {
std::atomic<long> g_reads{0};
}  // namespace

double now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // the vDSO: no system call
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long reads() { return g_reads.load(std::memory_order_relaxed); }

#ifdef BBPLAN_IPOPT_CLOCK
bool enabled() { return true; }
#else
bool enabled() { return false; }
#endif

}  // namespace bb::deform::ipopt_clock

#ifdef BBPLAN_IPOPT_CLOCK
// The definitions libipopt's calls bind to (ipopt_clock.hpp); the declarations are Ipopt's (IpUtils.hpp).
namespace Ipopt {
Number CpuTime() {
  bb::deform::ipopt_clock::g_reads.fetch_add(1, std::memory_order_relaxed);
  return bb::deform::ipopt_clock::now();
}
Number SysTime() {
  bb::deform::ipopt_clock::g_reads.fetch_add(1, std::memory_order_relaxed);
  return 0.0;
}
}  // namespace Ipopt
#endif
