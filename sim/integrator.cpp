#include "sim/integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_erk.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace helisim::sim {
namespace {

struct MethodName {
  IntegratorMethod method;
  const char* name;
};
constexpr MethodName kMethodNames[] = {
    {IntegratorMethod::kDopri5, "dopri5"},
    {IntegratorMethod::kArkodeErk, "arkode_erk"},
    {IntegratorMethod::kArkodeErkFixed, "arkode_erk_fixed"},
    {IntegratorMethod::kArkodeDirk, "arkode_dirk"},
    {IntegratorMethod::kCvodeBdf, "cvode_bdf"},
    {IntegratorMethod::kCvodeAdams, "cvode_adams"},
};

bool IsArkode(IntegratorMethod m) {
  return m == IntegratorMethod::kArkodeErk || m == IntegratorMethod::kArkodeErkFixed ||
         m == IntegratorMethod::kArkodeDirk;
}

int RootTrampoline(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* system = static_cast<OdeSystem*>(user);
  return system->Roots(t, N_VGetArrayPointer(y), g);
}

int RhsTrampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* system = static_cast<OdeSystem*>(user);
  return system->Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

// SUNDIALS reports errors through a handler; keep the text for the run's status instead of stderr.
void ErrHandler(int /*code*/, const char* module, const char* function, char* msg, void* user) {
  auto* last = static_cast<std::string*>(user);
  *last = std::string(module ? module : "SUNDIALS") + " " + (function ? function : "") + ": " + (msg ? msg : "");
}

void Check(int flag, const char* what) {
  if (flag < 0) throw IntegratorError(std::string("SUNDIALS: ") + what + " failed (flag " + std::to_string(flag) + ")");
}

// ---- the built-in Dormand-Prince 5(4) ---------------------------------------------------------
// Explicit embedded Runge-Kutta pair of Dormand & Prince (1980), the table ARKODE's
// ARKODE_DORMAND_PRINCE_7_4_5 holds, advanced with the 5th-order solution (local extrapolation),
// first-same-as-last within a tick. Error control as SUNDIALS': weighted RMS norm of the embedded
// error estimate with weights 1 / (rtol |y_n| + atol) at the step's start; a step is accepted when
// the norm is <= 1. Step-size controller: h_new = h min(5, max(0.2, 0.9 err^(-1/5))) (no growth
// after a rejection). Roots: the root functions are evaluated at the start and at the end of every
// step; a sign change is located on the step's cubic Hermite interpolant (Illinois regula falsi)
// to 1e-12 s and reported with the interpolated state there; the integration goes on from the end
// of the step (the right-hand side is continuous across the root).
namespace dp {
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176, a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// error coefficients: 5th-order weights minus 4th-order weights
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
}  // namespace dp

class Dopri5 {
 public:
  Dopri5(OdeSystem* system, const IntegratorOptions& o)
      : sys_(system), o_(o), n_(system->size()), nroots_(system->NumRoots()) {
    for (auto* v : {&y_, &y1_, &k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &tmp_})
      v->assign(static_cast<size_t>(n_), 0.0);
    g0_.assign(static_cast<size_t>(nroots_), 0.0);
    g1_.assign(static_cast<size_t>(nroots_), 0.0);
    gm_.assign(static_cast<size_t>(nroots_), 0.0);
  }

  void Restart(double t0, const double* x0) {
    std::memcpy(y_.data(), x0, sizeof(double) * static_cast<size_t>(n_));
    t_ = t0;
    have_f0_ = false;  // the inputs changed: f(t0, y0) is new
    if (nroots_ > 0) {
      sys_->Roots(t_, y_.data(), g0_.data());
      ++nge_;
    }
  }

  // Advances to exactly t_out; roots found on the way are appended to `result`. Returns 0, or a
  // negative flag with `why` set.
  int AdvanceTo(double t_out, double* x, AdvanceResult* result, std::string* why) {
    if (!have_f0_) {
      if (const int f = Eval(t_, y_.data(), k1_.data()); f != 0)
        return Fail(f, "the right-hand side failed at the start", why);
      have_f0_ = true;
    }
    if (!(h_ > 0.0)) h_ = InitialStep(t_out);
    long steps_here = 0;
    int consecutive_failures = 0;
    while (t_ < t_out) {
      if (++steps_here > o_.max_steps_per_tick) return Fail(-1, "too many steps in one tick", why);
      const double span = t_out - t_;
      double h = h_;
      bool last = false;
      if (h >= span * (1.0 - 1e-10)) {
        h = span;
        last = true;
      }
      if (h < 1e-14 * std::max(1.0, std::abs(t_)))
        return Fail(-3, "the step size fell below the time's resolution", why);
      double err = 0.0;
      const int flag = Step(h, &err);
      if (flag < 0) return Fail(flag, "the right-hand side failed (unrecoverable)", why);
      if (flag > 0 || !(err <= 1.0)) {
        // rejected: a recoverable right-hand-side failure or the error test
        ++netf_;
        if (++consecutive_failures > 50) return Fail(-4, "repeated error-test failures", why);
        h_ = flag > 0 || !std::isfinite(err) ? 0.25 * h : h * std::max(0.2, 0.9 * std::pow(err, -0.2));
        continue;
      }
      ++nst_;
      const double fac = err > 0.0 ? std::min(5.0, std::max(0.2, 0.9 * std::pow(err, -0.2))) : 5.0;
      const double h_next = h * (consecutive_failures > 0 ? std::min(1.0, fac) : fac);
      consecutive_failures = 0;
      const double t1 = last ? t_out : t_ + h;
      if (nroots_ > 0) FindRoots(t1, h, result);
      t_ = t1;
      y_.swap(y1_);
      k1_.swap(k7_);  // first same as last
      // a step cut short by the tick does not shrink the next one
      h_ = (last && h < h_ && h_next >= h) ? std::max(h_, h_next) : h_next;
    }
    std::memcpy(x, y_.data(), sizeof(double) * static_cast<size_t>(n_));
    return 0;
  }

  long steps() const { return nst_; }
  long rhs_evals() const { return nfe_; }
  long error_test_failures() const { return netf_; }

 private:
  int Eval(double t, const double* y, double* f) {
    ++nfe_;
    return sys_->Rhs(t, y, f);
  }

  int Fail(int flag, const char* what, std::string* why) {
    *why = std::string("dopri5: ") + what + " at t = " + std::to_string(t_) + " s";
    return flag < 0 ? flag : -1;
  }

  // Hairer, Norsett & Wanner's starting step, bounded by the interval
  double InitialStep(double t_out) {
    const double span = t_out - t_;
    double d0 = 0.0, d1 = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double w = o_.rtol * std::abs(y_[i]) + o_.atol;
      d0 += (y_[i] / w) * (y_[i] / w);
      d1 += (k1_[i] / w) * (k1_[i] / w);
    }
    d0 = std::sqrt(d0 / n_);
    d1 = std::sqrt(d1 / n_);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, span);
    for (int i = 0; i < n_; ++i) tmp_[i] = y_[i] + h0 * k1_[i];
    if (Eval(t_ + h0, tmp_.data(), k2_.data()) != 0) return std::min(1e-6, span);
    double d2 = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double w = o_.rtol * std::abs(y_[i]) + o_.atol;
      d2 += ((k2_[i] - k1_[i]) / w) * ((k2_[i] - k1_[i]) / w);
    }
    d2 = std::sqrt(d2 / n_) / h0;
    const double dm = std::max(d1, d2);
    const double h1 = dm <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dm, 0.2);
    return std::min({100.0 * h0, h1, span});
  }

  // one trial step of size h from (t_, y_, k1_): y1_ and k7_ = f(t + h, y1_); the error norm in *err
  int Step(double h, double* err) {
    using namespace dp;
    const int n = n_;
    const double t = t_;
    const double* y = y_.data();
    const double* k1 = k1_.data();
    double* k2 = k2_.data();
    double* k3 = k3_.data();
    double* k4 = k4_.data();
    double* k5 = k5_.data();
    double* k6 = k6_.data();
    double* k7 = k7_.data();
    double* yt = tmp_.data();
    double* y1 = y1_.data();
    int f;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a21 * k1[i]);
    if ((f = Eval(t + c2 * h, yt, k2)) != 0) return f;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    if ((f = Eval(t + c3 * h, yt, k3)) != 0) return f;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    if ((f = Eval(t + c4 * h, yt, k4)) != 0) return f;
    for (int i = 0; i < n; ++i) yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    if ((f = Eval(t + c5 * h, yt, k5)) != 0) return f;
    for (int i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    if ((f = Eval(t + h, yt, k6)) != 0) return f;
    for (int i = 0; i < n; ++i)
      y1[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
    if ((f = Eval(t + h, y1, k7)) != 0) return f;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double w = e / (o_.rtol * std::abs(y[i]) + o_.atol);
      sum += w * w;
    }
    *err = std::sqrt(sum / n);
    return 0;
  }

  // cubic Hermite interpolant of the step (t_, y_, k1_) -> (t_ + h, y1_, k7_) at fraction s
  void Interpolate(double s, double h, double* out) const {
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    for (int i = 0; i < n_; ++i) out[i] = h00 * y_[i] + h10 * h * k1_[i] + h01 * y1_[i] + h11 * h * k7_[i];
  }

  void FindRoots(double t1, double h, AdvanceResult* result) {
    sys_->Roots(t1, y1_.data(), g1_.data());
    ++nge_;
    // the first root function's crossing decides (the interface reports one direction per root)
    int crossing = -1;
    for (int r = 0; r < nroots_; ++r) {
      if ((g0_[r] < 0.0 && g1_[r] >= 0.0) || (g0_[r] > 0.0 && g1_[r] <= 0.0)) {
        crossing = r;
        break;
      }
    }
    if (crossing >= 0) {
      // Illinois regula falsi on s in [0, 1] for g_crossing
      double sa = 0.0, sb = 1.0, ga = g0_[crossing], gb = g1_[crossing];
      int side = 0;
      std::vector<double>& ym = tmp_;
      const double s_tol = 1e-12 / std::max(h, 1e-300);
      double s = 1.0;
      for (int it = 0; it < 100 && gb != 0.0 && sb - sa > s_tol; ++it) {
        s = (sa * gb - sb * ga) / (gb - ga);
        if (!(s > sa && s < sb)) s = 0.5 * (sa + sb);
        Interpolate(s, h, ym.data());
        sys_->Roots(t_ + s * h, ym.data(), gm_.data());
        ++nge_;
        const double gs = gm_[crossing];
        if (gs == 0.0) {
          sb = s;
          gb = 0.0;
          break;
        }
        if ((gs < 0.0) == (ga < 0.0)) {
          sa = s;
          ga = gs;
          if (side == -1) gb *= 0.5;
          side = -1;
        } else {
          sb = s;
          gb = gs;
          if (side == 1) ga *= 0.5;
          side = 1;
        }
      }
      const double t_root = sb >= 1.0 ? t1 : t_ + sb * h;
      if (sb >= 1.0)
        ym = y1_;
      else
        Interpolate(sb, h, ym.data());
      result->root_times.push_back(t_root);
      result->root_states.emplace_back(ym.begin(), ym.end());
      result->root_directions.push_back(g1_[crossing] > g0_[crossing] ? 1 : -1);
    }
    g0_.swap(g1_);
  }

  OdeSystem* sys_;
  IntegratorOptions o_;
  int n_, nroots_;
  double t_ = 0.0;
  double h_ = 0.0;  // the step the controller would try next
  bool have_f0_ = false;
  std::vector<double> y_, y1_, k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_;
  std::vector<double> g0_, g1_, gm_;
  long nst_ = 0, nfe_ = 0, netf_ = 0, nge_ = 0;
};

}  // namespace

bool ParseIntegratorMethod(const std::string& name, IntegratorMethod* method) {
  for (const auto& m : kMethodNames) {
    if (name == m.name) {
      *method = m.method;
      return true;
    }
  }
  return false;
}

std::string IntegratorMethodName(IntegratorMethod method) {
  for (const auto& m : kMethodNames)
    if (m.method == method) return m.name;
  return "unknown";
}

const std::vector<std::string>& IntegratorMethodNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& m : kMethodNames) v.emplace_back(m.name);
    return v;
  }();
  return names;
}

const std::vector<std::string>& ErkTableNames() {
  static const std::vector<std::string> names = {
      "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
      "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
      "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
      "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8"};
  return names;
}

struct Integrator::Impl {
  OdeSystem* system = nullptr;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNNonlinearSolver nls = nullptr;
  void* mem = nullptr;
  bool arkode = true;
  bool started = false;
  std::unique_ptr<Dopri5> dopri;  // the built-in method (no SUNDIALS memory then)
  // Counters may or may not be zeroed by a restart: totals are kept as folded + (now - at_restart).
  long folded[3] = {0, 0, 0};
  long at_restart[3] = {0, 0, 0};
  long restarts = 0;
  std::string last_error;

  void ReadCounters(long out[3]) const {
    long nfe = 0, nfi = 0, netf = 0, nst = 0;
    if (dopri) {
      nst = dopri->steps();
      nfe = dopri->rhs_evals();
      netf = dopri->error_test_failures();
    } else if (arkode) {
      ARKStepGetNumSteps(mem, &nst);
      ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
      ARKStepGetNumErrTestFails(mem, &netf);
    } else {
      CVodeGetNumSteps(mem, &nst);
      CVodeGetNumRhsEvals(mem, &nfe);
      CVodeGetNumErrTestFails(mem, &netf);
    }
    out[0] = nst;
    out[1] = nfe + nfi;
    out[2] = netf;
  }

  ~Impl() {
    if (mem) {
      if (arkode)
        ARKStepFree(&mem);
      else
        CVodeFree(&mem);
    }
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

Integrator::Integrator(OdeSystem* system, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options) {
  if (!system || system->size() <= 0) throw IntegratorError("integrator: no system");
  if (!(options.rtol > 0) || !(options.atol > 0)) throw IntegratorError("integrator: tolerances must be > 0");
  if (!(options.fixed_step > 0)) throw IntegratorError("integrator: fixed_step must be > 0");
  impl_->system = system;
  if (options.method == IntegratorMethod::kDopri5) {
    impl_->dopri = std::make_unique<Dopri5>(system, options);
    impl_->arkode = false;
    return;
  }
  impl_->arkode = IsArkode(options.method);
  Check(SUNContext_Create(nullptr, &impl_->ctx), "SUNContext_Create");
  const int n = system->size();
  impl_->y = N_VNew_Serial(n, impl_->ctx);
  if (!impl_->y) throw IntegratorError("integrator: N_VNew_Serial failed");
  N_VConst(0.0, impl_->y);
}

Integrator::~Integrator() = default;

void Integrator::Restart(double t0, const double* x0) {
  Impl& s = *impl_;
  if (s.dopri) {
    // a one-step method: only f(t0, x0) and the root functions at x0 are new; the step size stays
    if (s.started) ++s.restarts;
    s.started = true;
    t_ = t0;
    s.dopri->Restart(t0, x0);
    return;
  }
  const int n = s.system->size();
  std::memcpy(N_VGetArrayPointer(s.y), x0, sizeof(double) * static_cast<size_t>(n));
  t_ = t0;
  if (s.started) {
    long now[3];
    s.ReadCounters(now);
    for (int i = 0; i < 3; ++i) s.folded[i] += now[i] - s.at_restart[i];
    ++s.restarts;
    if (s.arkode) {
      // Keep the last step size: a one-step method needs no history, so nothing else is lost.
      // the step the controller would try next, not the last one (cut short by the tick)
      sunrealtype h = 0.0;
      ARKStepGetCurrentStep(s.mem, &h);
      if (options_.method != IntegratorMethod::kArkodeErkFixed && h > 0) ARKStepSetInitStep(s.mem, h);
      Check(ARKStepReset(s.mem, t0, s.y), "ARKStepReset");
    } else {
      Check(CVodeReInit(s.mem, t0, s.y), "CVodeReInit");
    }
    s.ReadCounters(s.at_restart);
    return;
  }

  s.started = true;
  switch (options_.method) {
    case IntegratorMethod::kDopri5:  // handled above
      break;
    case IntegratorMethod::kArkodeErk:
    case IntegratorMethod::kArkodeErkFixed: {
      s.mem = ARKStepCreate(RhsTrampoline, nullptr, t0, s.y, s.ctx);
      if (!s.mem) throw IntegratorError("ARKStepCreate failed");
      if (!options_.erk_table.empty()) {
        Check(ARKStepSetTableName(s.mem, "ARKODE_DIRK_NONE", options_.erk_table.c_str()),
              ("ARKStepSetTableName(" + options_.erk_table + ")").c_str());
      } else if (options_.method == IntegratorMethod::kArkodeErk) {
        Check(ARKStepSetTableNum(s.mem, ARKODE_DIRK_NONE, ARKODE_DORMAND_PRINCE_7_4_5), "ARKStepSetTableNum");
      } else {
        Check(ARKStepSetTableNum(s.mem, ARKODE_DIRK_NONE, ARKODE_ZONNEVELD_5_3_4), "ARKStepSetTableNum");
      }
      break;
    }
    case IntegratorMethod::kArkodeDirk: {
      s.mem = ARKStepCreate(nullptr, RhsTrampoline, t0, s.y, s.ctx);
      if (!s.mem) throw IntegratorError("ARKStepCreate failed");
      s.jac = SUNDenseMatrix(n, n, s.ctx);
      s.ls = SUNLinSol_Dense(s.y, s.jac, s.ctx);
      Check(ARKStepSetLinearSolver(s.mem, s.ls, s.jac), "ARKStepSetLinearSolver");
      break;
    }
    case IntegratorMethod::kCvodeBdf:
    case IntegratorMethod::kCvodeAdams: {
      const bool bdf = options_.method == IntegratorMethod::kCvodeBdf;
      s.mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, s.ctx);
      if (!s.mem) throw IntegratorError("CVodeCreate failed");
      Check(CVodeInit(s.mem, RhsTrampoline, t0, s.y), "CVodeInit");
      if (bdf) {
        s.jac = SUNDenseMatrix(n, n, s.ctx);
        s.ls = SUNLinSol_Dense(s.y, s.jac, s.ctx);
        Check(CVodeSetLinearSolver(s.mem, s.ls, s.jac), "CVodeSetLinearSolver");
      } else {
        s.nls = SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
        Check(CVodeSetNonlinearSolver(s.mem, s.nls), "CVodeSetNonlinearSolver");
      }
      break;
    }
  }
  if (s.arkode) {
    Check(ARKStepSetUserData(s.mem, s.system), "ARKStepSetUserData");
    Check(ARKStepSetErrHandlerFn(s.mem, ErrHandler, &s.last_error), "ARKStepSetErrHandlerFn");
    Check(ARKStepSStolerances(s.mem, options_.rtol, options_.atol), "ARKStepSStolerances");
    Check(ARKStepSetMaxNumSteps(s.mem, options_.max_steps_per_tick), "ARKStepSetMaxNumSteps");
    if (s.system->NumRoots() > 0)
      Check(ARKStepRootInit(s.mem, s.system->NumRoots(), RootTrampoline), "ARKStepRootInit");
  } else {
    Check(CVodeSetUserData(s.mem, s.system), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(s.mem, ErrHandler, &s.last_error), "CVodeSetErrHandlerFn");
    Check(CVodeSStolerances(s.mem, options_.rtol, options_.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(s.mem, options_.max_steps_per_tick), "CVodeSetMaxNumSteps");
    if (s.system->NumRoots() > 0) Check(CVodeRootInit(s.mem, s.system->NumRoots(), RootTrampoline), "CVodeRootInit");
  }
  s.ReadCounters(s.at_restart);
}

AdvanceResult Integrator::AdvanceTo(double t_out, double* x) {
  Impl& s = *impl_;
  AdvanceResult result;
  if (!s.started) throw IntegratorError("integrator: AdvanceTo before Restart");
  if (!(t_out > t_)) {
    result.ok = false;
    result.message = "AdvanceTo: t_out is not after the current time";
    return result;
  }
  if (s.dopri) {
    const int f = s.dopri->AdvanceTo(t_out, x, &result, &result.message);
    if (f < 0) {
      result.ok = false;
      result.flag = f;
      return result;
    }
    t_ = t_out;
    return result;
  }
  sunrealtype t_reached = t_;
  int flag = 0;
  if (s.arkode) {
    if (options_.method == IntegratorMethod::kArkodeErkFixed) {
      const double span = t_out - t_;
      const double steps = std::max(1.0, std::ceil(span / options_.fixed_step - 1e-9));
      ARKStepSetFixedStep(s.mem, span / steps);
    }
    ARKStepSetStopTime(s.mem, t_out);
    for (;;) {
      flag = ARKStepEvolve(s.mem, t_out, s.y, &t_reached, ARK_NORMAL);
      if (flag != ARK_ROOT_RETURN) break;
      result.root_times.push_back(t_reached);  // located to the solver's root tolerance; go on
      const double* yr = N_VGetArrayPointer(s.y);
      result.root_states.emplace_back(yr, yr + s.system->size());
      std::vector<int> info(static_cast<size_t>(s.system->NumRoots()), 0);
      ARKStepGetRootInfo(s.mem, info.data());
      result.root_directions.push_back(info[0]);
      if (t_reached >= t_out) break;
    }
  } else {
    CVodeSetStopTime(s.mem, t_out);
    for (;;) {
      flag = CVode(s.mem, t_out, s.y, &t_reached, CV_NORMAL);
      if (flag != CV_ROOT_RETURN) break;
      result.root_times.push_back(t_reached);
      const double* yr = N_VGetArrayPointer(s.y);
      result.root_states.emplace_back(yr, yr + s.system->size());
      std::vector<int> info(static_cast<size_t>(s.system->NumRoots()), 0);
      CVodeGetRootInfo(s.mem, info.data());
      result.root_directions.push_back(info[0]);
      if (t_reached >= t_out) break;
    }
  }
  if (flag < 0) {
    result.ok = false;
    result.flag = flag;
    char* name = s.arkode ? ARKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
    result.message =
        std::string(name ? name : "unknown SUNDIALS failure") + (s.last_error.empty() ? "" : " (" + s.last_error + ")");
    std::free(name);  // SUNDIALS allocates the name with malloc
    return result;
  }
  t_ = t_out;  // stop time: reached exactly
  std::memcpy(x, N_VGetArrayPointer(s.y), sizeof(double) * static_cast<size_t>(s.system->size()));
  return result;
}

IntegratorStats Integrator::stats() const {
  IntegratorStats st;
  const Impl& s = *impl_;
  if (!s.started) return st;
  long now[3];
  s.ReadCounters(now);
  st.steps = s.folded[0] + now[0] - s.at_restart[0];
  st.rhs_evals = s.folded[1] + now[1] - s.at_restart[1];
  st.error_test_failures = s.folded[2] + now[2] - s.at_restart[2];
  st.restarts = s.restarts;
  return st;
}

}  // namespace helisim::sim
