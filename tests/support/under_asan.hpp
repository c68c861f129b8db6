#pragma once
// Test support: CARBODY_TEST_UNDER_ASAN is defined in the AddressSanitizer build (gcc:
// __SANITIZE_ADDRESS__, clang: __has_feature), for the tests whose measurement ASan's allocator
// changes (glibc tunables, RSS held by the quarantine of freed blocks).
#if defined(__SANITIZE_ADDRESS__)
#define CARBODY_TEST_UNDER_ASAN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CARBODY_TEST_UNDER_ASAN
#endif
#endif
