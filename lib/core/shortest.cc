// shortest.cc — the shortest decimal that reads back as the same double, through Google's
// double-conversion (Debian libdouble-conversion-dev), behind a C function for buf.c. This
// is lib's only C++ file: the library is the field's well-kept implementation of shortest
// round-trip printing (Grisu with a bignum fallback), about ten times faster than glibc's
// %.17g, and its digits are never longer than %.17g's.
#include <double-conversion/double-conversion.h>

extern "C" int sl__shortest(double v, char *buf, int size);

// Writes v (finite) into buf in ECMAScript number form (valid JSON: "1.5", "-2e-7",
// "1e+21"); returns the length, or -1 when it does not fit.
extern "C" int sl__shortest(double v, char *buf, int size)
{
    double_conversion::StringBuilder sb(buf, size);
    if (!double_conversion::DoubleToStringConverter::EcmaScriptConverter().ToShortest(v, &sb))
        return -1;
    int n = sb.position();
    sb.Finalize();
    return n;
}
