// Test support for the PowerPC 750 target only (linked into its CppUTest runners, never into the
// on-board libraries, which use no libm transcendental at all).
//
// Debian's glibc for 32-bit PowerPC saves the FPSCR with mffsl in its double-precision
// transcendentals; real older cores execute it as mffs, but qemu-ppc's 32-bit CPU models reject
// it (SIGILL). The tests take reference values from libm, so on this target the double functions
// they use are provided here from glibc's long double (IBM double-double, ~106 bits) functions,
// which do not trap, rounded once to double: references as accurate as the host's, still
// independent of the code under test.
#include <cmath>

extern "C" {
double sin(double x) { return static_cast<double>(sinl(x)); }
double cos(double x) { return static_cast<double>(cosl(x)); }
void sincos(double x, double* s, double* c) {
  *s = static_cast<double>(sinl(x));
  *c = static_cast<double>(cosl(x));
}
double tan(double x) { return static_cast<double>(tanl(x)); }
double atan(double x) { return static_cast<double>(atanl(x)); }
double atan2(double y, double x) { return static_cast<double>(atan2l(y, x)); }
double asin(double x) { return static_cast<double>(asinl(x)); }
double acos(double x) { return static_cast<double>(acosl(x)); }
}
