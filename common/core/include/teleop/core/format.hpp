#pragma once
// Numbers as the project's CSV, YAML and JSON writers and its messages write them.

#include <string>

namespace teleop {

/// The shortest text that reads back as the same double (std::to_chars): "0.1", "1e+300",
/// "-0", "nan", "-nan", "inf", "-inf".
std::string format_double(double v);
/// Appends format_double(v) to `out`.
void append_double(std::string& out, double v);

/// `v` with `significant_digits` (1..17) significant digits, byte for byte as printf's
/// "%.Ng" writes it (trailing zeros dropped); 17 digits read back as the same double. For
/// formats whose files are compared byte for byte (the model files).
std::string format_double(double v, int significant_digits);
/// Appends format_double(v, significant_digits) to `out`.
void append_double(std::string& out, double v, int significant_digits);

}  // namespace teleop
