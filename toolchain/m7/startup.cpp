// Cortex-M7 start for qemu-system-arm -M mps2-an500: the vector table at address 0, a reset
// handler that enables the FPU (CP10/CP11 full access) and then enters newlib's start (_start,
// semihosting crt0: zeroes .bss, sets up the heap and argv, runs constructors, calls main).
#include <cstdint>

extern "C" void _start(void);
extern "C" uint32_t __stack_top;

extern "C" [[noreturn]] void Reset_Handler(void) {
  volatile uint32_t* const cpacr = reinterpret_cast<volatile uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");
  _start();
  for (;;) {
  }
}

extern "C" [[noreturn]] void Fault_Handler(void) {
  for (;;) {
  }
}

using Handler = void (*)(void);
extern "C" __attribute__((section(".isr_vector"), used)) const Handler g_vector_table[16] = {
    reinterpret_cast<Handler>(&__stack_top), Reset_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    nullptr, nullptr, nullptr, nullptr,
    Fault_Handler, Fault_Handler, nullptr, Fault_Handler, Fault_Handler};

// Semihosting has no mkdir: the call fails cleanly (lfe-sim simple then reports that it cannot
// create its output directory; the replay does not need it).
#include <cerrno>
#include <sys/types.h>
extern "C" int mkdir(const char*, mode_t) {
  errno = ENOSYS;
  return -1;
}
