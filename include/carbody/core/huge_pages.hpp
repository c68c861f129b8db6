#pragma once
/// Transparent huge pages for the process's large allocations (glibc tunable
/// glibc.malloc.hugetlb=1, glibc ≥ 2.35).
///
/// Why: the solver's working set is a few very large arrays (the CHOLMOD factor, up to 9 GB at
/// 3.7M DOF; the Krylov basis; n × p blocks allocated per step). glibc serves every allocation
/// above 32 MB by a fresh mmap, and each 4 KiB page of it faults on first touch; on the
/// virtualised 2-core machines we run on, a page fault is expensive (a 39 MB copy into a fresh
/// matrix took 89 ms, 0.44 GB/s). With glibc.malloc.hugetlb=1, malloc marks its mappings
/// MADV_HUGEPAGE and the kernel (transparent_hugepage = madvise, Debian's default) backs them
/// with 2 MiB pages: measured on the 614k-DOF coach (solver_bench, 67 modes), factorisation
/// 13.8 → 9.9 s, block solves 36.0 → 24.3 s, eigensolver 79 → 54 s, same peak RSS.
/// The tunable is read when the process starts, so it is set by re-executing the program once
/// (execv of /proc/self/exe with the same arguments). Nothing happens when it is already set,
/// when CARBODY_NO_HUGE_PAGES is set, or when the exec fails (the run continues with 4 KiB
/// pages). Limitations: Linux with glibc only; no effect when the kernel's transparent_hugepage
/// is "never".
namespace carbody {

/// Call first in main(); returns only if the process keeps running as it is.
void restart_with_huge_pages(char** argv);

}  // namespace carbody
