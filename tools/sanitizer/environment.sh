# Sourced by tools/run-sanitizers.sh (and by hand before running a build-asan/ binary): the
# sanitizer runtime options of the checking build.
#   detect_leaks=1       LeakSanitizer at exit (the default on x86-64 Linux, stated)
#   halt_on_error=1      UBSan stops at the first report (the build has -fno-sanitize-recover)
#   suppressions         findings inside third-party libraries, each argued in the file
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer  # from llvm-14
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$here/ubsan.supp
export LSAN_OPTIONS=suppressions=$here/lsan.supp:print_suppressions=0
