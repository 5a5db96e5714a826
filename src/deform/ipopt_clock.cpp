#include "deform/ipopt_clock.hpp"

#include <IpUtils.hpp>
#include <ctime>

namespace bb::deform::ipopt_clock {
namespace {
thread_local long g_reads = 0;  // per thread: no shared cache line among threads solving at once
}  // namespace

double now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // the vDSO: no system call
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long reads() { return g_reads; }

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
  ++bb::deform::ipopt_clock::g_reads;
  return bb::deform::ipopt_clock::now();
}
Number SysTime() {
  ++bb::deform::ipopt_clock::g_reads;
  return 0.0;
}
}  // namespace Ipopt
#endif
