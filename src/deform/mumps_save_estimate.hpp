#pragma once
// MUMPS's estimate of a saved instance's size, skipped. MUMPS 5 (Debian's 5.5, Ipopt's linear
// solver for the sparse deformation form) computes after every job and at the start of every solve
// the bytes that saving the instance to disk (JOB = 7) would take: DMUMPS_COMPUTE_MEMORY_SAVE walks
// every component of its structure by name, with Fortran string comparisons, only to report the
// result (KEEP8(55)-(58), RINFO(7)-(8), RINFOG(17)-(18)). Ipopt never saves an instance nor reads
// those entries. On the deformations' small KKT systems that walk was 7.3% of the samples of a
// 12-crossing solve (perf, docs/performance.md, session 21). libdmumps calls the routine through its
// procedure linkage table, so mumps_save_estimate.cpp defines it in the toolkit and the dynamic
// linker binds MUMPS's calls there (a program's own symbols come first): it reports 0 bytes. The
// factorisations and solves are the same to the bit. Configure with
// -DBBPLAN_SKIP_MUMPS_SAVE_ESTIMATE=OFF to keep MUMPS's own routine (CMake keeps it for a MUMPS
// other than 5.x, or linked statically).
namespace bb::deform::mumps_save_estimate {

/// Calls of MUMPS's save estimate on the calling thread that reached the toolkit's definition (0
/// when it is not built, or when the dynamic linker bound MUMPS's calls elsewhere): a test of the
/// binding.
[[nodiscard]] long skipped();

/// Whether the toolkit was built with its definition (BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE).
[[nodiscard]] bool enabled();

/// Called by run_ipopt: links the definition into every program that runs Ipopt.
void link();

}  // namespace bb::deform::mumps_save_estimate
