#pragma once
// The floating-point environment of every thread that computes simulation results.

namespace hapsim::engine {

/// Sets this thread's floating-point environment to C's default (FE_DFL_ENV): round to nearest,
/// every exception masked, denormals kept (MXCSR 0x1f80, no flush-to-zero, no denormals-are-zero)
/// and x87 at its default precision. A thread inherits its creator's environment, and a library
/// may change it (Embree asks for flush-to-zero; Mesa sets it on its threads), so each thread that
/// computes calls this first (docs/determinism.md).
void pinFloatingPoint();

}  // namespace hapsim::engine
