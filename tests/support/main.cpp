// Shared CppUTest main for every runner.
#include <CppUTest/CommandLineTestRunner.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

// Under AddressSanitizer (preset asan, make asan-test) CppUTest's own leak detector is switched
// off: Debian's libCppUTest.a defines the global operator new/delete (they replace ASan's), and
// with its detector on, every allocation gets CppUTest's guard bytes and bookkeeping, so ASan sees
// CppUTest's blocks instead of the test's. Switched off, CppUTest's operators forward to
// malloc/free, which ASan checks (overflow, use after free, double free), and LeakSanitizer checks
// the whole run for leaks at exit instead of CppUTest per test. Not detectable this way:
// new/delete vs malloc/free mismatches (CppUTest's operators are in between). Other builds keep
// CppUTest's per-test leak check.
#if defined(__SANITIZE_ADDRESS__)
#define LFE_TESTS_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LFE_TESTS_UNDER_ASAN 1
#endif
#endif

int main(int argc, char** argv) {
#ifdef LFE_TESTS_UNDER_ASAN
  MemoryLeakWarningPlugin::turnOffNewDeleteOverloads();
#endif
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
