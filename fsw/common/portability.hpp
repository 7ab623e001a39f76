// The one portability header of the on-board code (fsw/ and on-board hal/): the only place where
// a compiler-specific construct may appear. Everything here has a standard fallback, and neither
// a result nor a budget depends on it.
//
// Include LAST in every .cpp of fsw/ and on-board hal/ (after all other headers).
//
// Poisoning. libm transcendentals differ in the last bit between glibc, newlib and others, so the
// on-board code uses its own kernels (math/trig.hpp), and it never uses the heap. With GCC and
// Clang (both define __GNUC__ and honour `#pragma GCC poison`) any later use of these names is a
// compile error. Fallback for any other compiler: nothing here; the same rules are enforced by
// tests/audit_symbols.sh (the libraries' undefined symbols: only memset/memcpy/memmove) and by
// tests/audit_sources.py (no such identifier in fsw/ or hal/), which CI runs whatever compiler
// built the code. sqrt stays allowed: IEEE 754 requires it correctly rounded on every target.
#pragma once

#if defined(__GNUC__)
#pragma GCC poison sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh
#pragma GCC poison sinf cosf tanf asinf acosf atanf atan2f sinl cosl tanl atan2l
#pragma GCC poison exp exp2 expm1 log log2 log10 log1p pow cbrt hypot sincos
#pragma GCC poison expf logf powf
#pragma GCC poison malloc calloc realloc free
#endif
