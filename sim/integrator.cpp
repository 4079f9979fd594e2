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
    {IntegratorMethod::kArkodeErk, "arkode_erk"},   {IntegratorMethod::kArkodeErkFixed, "arkode_erk_fixed"},
    {IntegratorMethod::kArkodeDirk, "arkode_dirk"}, {IntegratorMethod::kCvodeBdf, "cvode_bdf"},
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
  // Counters may or may not be zeroed by a restart: totals are kept as folded + (now - at_restart).
  long folded[3] = {0, 0, 0};
  long at_restart[3] = {0, 0, 0};
  long restarts = 0;
  std::string last_error;

  void ReadCounters(long out[3]) const {
    long nfe = 0, nfi = 0, netf = 0, nst = 0;
    if (arkode) {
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
