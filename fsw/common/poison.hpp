// Include LAST in every .cpp of fsw/ and on-board hal/ (after all other headers).
// libm transcendentals differ in the last bit between glibc, newlib and others, so on-board
// code uses its own kernels (math/trig.hpp). Poisoning makes any later use a compile error.
// sqrt stays allowed: IEEE 754 requires it correctly rounded on every target.
#pragma once

#pragma GCC poison sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh
#pragma GCC poison sinf cosf tanf asinf acosf atanf atan2f sinl cosl tanl atan2l
#pragma GCC poison exp exp2 expm1 log log2 log10 log1p pow cbrt hypot sincos
#pragma GCC poison expf logf powf
#pragma GCC poison malloc calloc realloc free
