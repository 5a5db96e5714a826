#include "deform/mumps_save_estimate.hpp"

#include <cstdint>

namespace bb::deform::mumps_save_estimate {
namespace {
thread_local long g_skipped = 0;  // per thread: MUMPS runs on the thread of its Ipopt solve
}  // namespace

long skipped() { return g_skipped; }

#ifdef BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE
bool enabled() { return true; }
#else
bool enabled() { return false; }
#endif

void link() {}

}  // namespace bb::deform::mumps_save_estimate

#ifdef BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE
// SUBROUTINE DMUMPS_COMPUTE_MEMORY_SAVE(id, FILE_SIZE, STRUC_SIZE) of MUMPS 5's module
// DMUMPS_SAVE_RESTORE (gfortran's name for it; every argument by reference, the two sizes
// INTEGER(8), intent(out)): the sizes a save would take, 0 here (mumps_save_estimate.hpp).
extern "C" void __dmumps_save_restore_MOD_dmumps_compute_memory_save(void* /*id*/, std::int64_t* file_size,
                                                                       std::int64_t* struc_size) {
  ++bb::deform::mumps_save_estimate::g_skipped;
  *file_size = 0;
  *struc_size = 0;
}
#endif
