#pragma once
/// \file
/// An ODE integrator wrapper that knows nothing of helicopters: it integrates x' = f(t, x) between
/// control ticks, with the built-in Dormand-Prince 5(4) (the default) or SUNDIALS (ARKODE, CVODE).
/// Inputs change only at ticks and are held between them, so every AdvanceTo() stops at the tick:
/// no step crosses a tick, the tick is reached exactly, and the right-hand side is smooth inside
/// every step.
///
/// After an input change the integrator must forget the old right-hand side. A one-step method
/// restarts for free: the built-in Dormand-Prince and ARKODE's Runge-Kutta methods (ARKStepReset)
/// keep the step size and discard only the first-same-as-last stage. The built-in method does
/// nothing else per tick (one right-hand side and the root functions at the new start), where
/// SUNDIALS' reset, stop time and root search cost about as much again as the right-hand sides
/// (docs/performance.md). A multistep method (CVODE's BDF or Adams) loses its history and starts
/// again at order 1 with a small step: that is the cost docs/model.md measures.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace helisim::sim {

/// The right-hand side, a plain interface so that the wrapper stays free of model types.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  /// Writes f(t, x) into xdot. Returns 0 on success, > 0 for a recoverable failure (the integrator
  /// retries with a smaller step), < 0 for an unrecoverable one.
  virtual int Rhs(double t, const double* x, double* xdot) = 0;
  /// Number of root functions g_i(t, x) whose zero crossings the integrator locates (events such as
  /// a touchdown). 0: none.
  virtual int NumRoots() const { return 0; }
  /// Writes g(t, x) (NumRoots() values). Return 0 on success.
  virtual int Roots(double /*t*/, const double* /*x*/, double* /*g*/) { return 0; }
};

enum class IntegratorMethod {
  kDopri5,          ///< built-in Dormand-Prince 5(4), adaptive step (the default: no library overhead per tick)
  kArkodeErk,       ///< ARKODE explicit RK, adaptive step (default table: Dormand-Prince 5(4))
  kArkodeErkFixed,  ///< ARKODE explicit RK, fixed step (default table: Zonneveld 4(3))
  kArkodeDirk,      ///< ARKODE diagonally implicit RK, adaptive, dense Newton
  kCvodeBdf,        ///< CVODE BDF, dense Newton, restarted at every tick
  kCvodeAdams,      ///< CVODE Adams-Moulton, fixed-point iteration, restarted at every tick
};

/// Parses "dopri5", "arkode_erk", "arkode_erk_fixed", "arkode_dirk", "cvode_bdf", "cvode_adams".
/// Returns false on an unknown name.
bool ParseIntegratorMethod(const std::string& name, IntegratorMethod* method);
std::string IntegratorMethodName(IntegratorMethod method);
const std::vector<std::string>& IntegratorMethodNames();
/// Names of ARKODE's explicit Butcher tables (for IntegratorOptions::erk_table).
const std::vector<std::string>& ErkTableNames();

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kDopri5;
  double rtol = 1e-4;         ///< relative tolerance (-), adaptive methods
  double atol = 1e-6;         ///< absolute tolerance (state units), adaptive methods
  double fixed_step = 0.005;  ///< s, fixed-step method (the tick is split into equal steps <= this)
  std::string erk_table;      ///< ARKODE ERK Butcher table name, empty = method's default
  long max_steps_per_tick = 20000;
};

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;
  long error_test_failures = 0;
  long restarts = 0;
};

struct IntegratorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Outcome of one AdvanceTo(): integrator failure is a result of a run, not a program error.
struct AdvanceResult {
  bool ok = true;
  std::vector<double> root_times;                ///< s, zero crossings of the root functions located in the interval
  std::vector<std::vector<double>> root_states;  ///< the state at each root
  std::vector<int> root_directions;  ///< per root: -1 the (first) root function decreased through 0, +1 increased
  int flag = 0;                      ///< SUNDIALS return flag when !ok
  std::string message;               ///< why it failed
};

class Integrator {
 public:
  /// Throws IntegratorError if SUNDIALS cannot be set up (bad options, out of memory).
  Integrator(OdeSystem* system, const IntegratorOptions& options);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// (Re)starts at (t0, x0): after an input change or an external change of the state.
  void Restart(double t0, const double* x0);
  /// Integrates from the current time to exactly t_out and writes the state there into x.
  AdvanceResult AdvanceTo(double t_out, double* x);

  IntegratorStats stats() const;
  const IntegratorOptions& options() const { return options_; }
  double time() const { return t_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  IntegratorOptions options_;
  double t_ = 0.0;
};

}  // namespace helisim::sim
