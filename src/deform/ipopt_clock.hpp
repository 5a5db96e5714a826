#pragma once
// Ipopt's clock. Debian's Ipopt (3.11) times each of its tasks (every function evaluation, linear
// solve and barrier update) by reading getrusage twice as the task starts and twice as it ends,
// whatever print_timing_statistics says (3.14 added the option timing_statistics to switch that
// off). On this project's machines a getrusage is a system call of ~1.2 us, and those reads were
// 11% of a bb solve's samples (perf, docs/performance.md, session 20). Ipopt reads its clock through
// two functions of its own, Ipopt::CpuTime and Ipopt::SysTime, which libipopt calls through its
// procedure linkage table; ipopt_clock.cpp defines both in the toolkit, and the dynamic linker
// binds libipopt's calls to these definitions (a program's own symbols come first): CpuTime reads
// the monotonic clock (no system call), SysTime is 0. So Ipopt's timing statistics and its
// max_cpu_time count wall seconds rather than CPU seconds; the toolkit's time budgets do not use
// them (TerminationCondition, polled in the intermediate callback). Configure with
// -DBBPLAN_IPOPT_CLOCK=OFF to keep Ipopt's own clock (CMake turns it off for a static libipopt,
// whose clock cannot be replaced).
namespace bb::deform::ipopt_clock {

/// Seconds on the clock Ipopt reads (the monotonic clock; arbitrary origin).
[[nodiscard]] double now();

/// Reads of Ipopt's clock on the calling thread that went through the toolkit's definitions (0
/// when BBPLAN_IPOPT_CLOCK is off, or when the dynamic linker bound libipopt's calls elsewhere): a
/// test of the binding. The definitions are in the object file deform_with_ipopt's clock reads pull
/// into a program (ipopt_deformation.cpp, with run_ipopt and so every Ipopt solve of the toolkit).
[[nodiscard]] long reads();

/// Whether the toolkit was built with its definitions of Ipopt's clock (BBPLAN_IPOPT_CLOCK).
[[nodiscard]] bool enabled();

}  // namespace bb::deform::ipopt_clock
