#include "engine/analysis/laws.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>

#include <unsupported/Eigen/LevenbergMarquardt>

namespace brisance::analysis {
namespace {

// Slots of θ for one variant; -1 when absent.
struct Layout {
  int lnC1 = -1, a = -1, u = -1, bb = -1, lsf = -1, lnC2 = -1, v = -1, lsi = -1, lnC3 = -1,
      lsb = -1;
  int n = 0;
};

Layout layout_of(const LawSpec& s) {
  Layout L;
  int k = 0;
  L.lnC1 = k++;
  if (s.law == Law::eq3_2) {
    L.a = k++;
    L.lsf = k++;
    if (s.intermediate) {
      L.lnC2 = k++;
      L.v = k++;
    }
  } else {
    if (s.intermediate) {
      L.u = k++;
      L.lnC2 = k++;
      L.a = k++;
      L.lsi = k++;
    } else {
      L.bb = k++;
    }
  }
  if (s.boulders) {
    L.lnC3 = k++;
    L.lsb = k++;
  }
  L.n = k;
  return L;
}

// Keeps exp() finite whatever LM tries; the box is far outside any physical value.
double clampd(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }
constexpr double kLnSizeLo = -25, kLnSizeHi = 90;  // s_f, s_i, s_b in [1e-11, 1e39]
constexpr double kLnCLim = 300;

struct Internal {
  double lnC1 = 0, lnC2 = 0, lnC3 = 0, alpha = 0, beta = 0, eu = 0, ev = 0;
  double inv_sf = 0, inv_si = 0, inv_sb = 0;
};

Internal internal_of(const Layout& L, const LawSpec& spec, const Eigen::VectorXd& th) {
  Internal q;
  q.lnC1 = clampd(th[L.lnC1], -kLnCLim, kLnCLim);
  if (L.a >= 0) q.alpha = std::exp(clampd(th[L.a], -5, 3));
  if (spec.law == Law::eq3_2) {
    const double lsf = clampd(th[L.lsf], kLnSizeLo, kLnSizeHi);
    q.inv_sf = std::exp(-lsf);
    if (L.v >= 0) {
      q.ev = std::exp(clampd(th[L.v], -12, 4.5));
      q.inv_si = std::exp(-clampd(lsf + q.ev, kLnSizeLo, kLnSizeHi));
    }
  } else {
    if (L.u >= 0) {
      q.eu = std::exp(clampd(th[L.u], -12, 2.5));
      q.beta = q.alpha + q.eu;
      q.inv_si = std::exp(-clampd(th[L.lsi], kLnSizeLo, kLnSizeHi));
    } else {
      q.beta = std::exp(clampd(th[L.bb], -5, 3));
    }
  }
  if (L.lnC2 >= 0) q.lnC2 = clampd(th[L.lnC2], -kLnCLim, kLnCLim);
  if (L.lnC3 >= 0) {
    q.lnC3 = clampd(th[L.lnC3], -kLnCLim, kLnCLim);
    q.inv_sb = std::exp(-clampd(th[L.lsb], kLnSizeLo, kLnSizeHi));
  }
  return q;
}

// ln of the model at s and d(ln model)/dθ (accumulated with weight `wt` into grad).
// Returns the three term logs through `L_out`.
void terms_with_grad(const Layout& L, const LawSpec& spec, const Internal& q, double s,
                     double Lt[3], Eigen::VectorXd* g1, Eigen::VectorXd* g2,
                     Eigen::VectorXd* g3) {
  const double ls = std::log(s);
  Lt[0] = Lt[1] = Lt[2] = -std::numeric_limits<double>::infinity();
  if (spec.law == Law::eq3_2) {
    Lt[0] = q.lnC1 - q.alpha * ls - s * q.inv_sf;
    if (g1) {
      (*g1)[L.lnC1] = 1;
      (*g1)[L.a] = -q.alpha * ls;
      (*g1)[L.lsf] = s * q.inv_sf;
    }
    if (L.lnC2 >= 0) {
      Lt[1] = q.lnC2 - q.alpha * ls - s * q.inv_si;
      if (g2) {
        (*g2)[L.lnC2] = 1;
        (*g2)[L.a] = -q.alpha * ls;
        (*g2)[L.lsf] = s * q.inv_si;
        (*g2)[L.v] = s * q.inv_si * q.ev;
      }
    }
  } else {
    Lt[0] = q.lnC1 - q.beta * ls;
    if (g1) {
      (*g1)[L.lnC1] = 1;
      if (L.u >= 0) {
        (*g1)[L.u] = -q.eu * ls;
        (*g1)[L.a] = -q.alpha * ls;
      } else {
        (*g1)[L.bb] = -q.beta * ls;
      }
    }
    if (L.lnC2 >= 0) {
      Lt[1] = q.lnC2 - q.alpha * ls - s * q.inv_si;
      if (g2) {
        (*g2)[L.lnC2] = 1;
        (*g2)[L.a] = -q.alpha * ls;
        (*g2)[L.lsi] = s * q.inv_si;
      }
    }
  }
  if (L.lnC3 >= 0) {
    Lt[2] = q.lnC3 - s * q.inv_sb;
    if (g3) {
      (*g3)[L.lnC3] = 1;
      (*g3)[L.lsb] = s * q.inv_sb;
    }
  }
}

// 8-point Gauss–Legendre on [-1, 1].
constexpr double kGLx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                            -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                            0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                            0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                            0.2223810344533745, 0.1012285362903763};
// 4-point rule: enough for the usual log bins (< a factor 2 wide).
constexpr double kGL4x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                             0.8611363115940526};
constexpr double kGL4w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                             0.3478548451374538};

// ln of the model for one data point and its gradient, as an average over the bin in ln s
// for count data: (1/(hi−lo)) ∫ n(s) ds = (1/(hi−lo)) ∫ n(e^t) e^t dt.
double point_log_and_grad(const Layout& L, const LawSpec& spec, const Internal& q,
                          const NsPoint& p, Eigen::VectorXd* grad) {
  Eigen::VectorXd g1, g2, g3;
  if (grad) {
    g1 = Eigen::VectorXd::Zero(L.n);
    g2 = Eigen::VectorXd::Zero(L.n);
    g3 = Eigen::VectorXd::Zero(L.n);
    grad->setZero(L.n);
  }
  if (!p.bin_average || !(p.s_hi > p.s_lo) || !(p.s_lo > 0)) {
    double Lt[3];
    terms_with_grad(L, spec, q, p.s, Lt, grad ? &g1 : nullptr, grad ? &g2 : nullptr,
                    grad ? &g3 : nullptr);
    const double mx = std::max({Lt[0], Lt[1], Lt[2]});
    double sum = 0, e[3];
    for (int j = 0; j < 3; ++j) sum += (e[j] = std::exp(Lt[j] - mx));
    if (grad) *grad = (e[0] * g1 + e[1] * g2 + e[2] * g3) / sum;
    return mx + std::log(sum);
  }
  const double t0 = std::log(p.s_lo), t1 = std::log(p.s_hi);
  const double half = 0.5 * (t1 - t0), mid = 0.5 * (t1 + t0);
  const bool narrow = t1 - t0 < 0.7;
  const int nq = narrow ? 4 : 8;
  const double* qx = narrow ? kGL4x : kGLx;
  const double* qw = narrow ? kGL4w : kGLw;
  double logs[8][3];
  Eigen::VectorXd G[8][3];
  double mx = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < nq; ++k) {
    const double t = mid + half * qx[k];
    if (grad)
      for (int j = 0; j < 3; ++j) G[k][j] = Eigen::VectorXd::Zero(L.n);
    terms_with_grad(L, spec, q, std::exp(t), logs[k], grad ? &G[k][0] : nullptr,
                    grad ? &G[k][1] : nullptr, grad ? &G[k][2] : nullptr);
    for (int j = 0; j < 3; ++j) {
      logs[k][j] += std::log(qw[k] * half) + t;
      mx = std::max(mx, logs[k][j]);
    }
  }
  double sum = 0;
  for (int k = 0; k < nq; ++k)
    for (int j = 0; j < 3; ++j) {
      const double e = std::exp(logs[k][j] - mx);
      sum += e;
      if (grad && e > 0) *grad += e * G[k][j];
    }
  if (grad) *grad /= sum;
  return mx + std::log(sum) - std::log(p.s_hi - p.s_lo);
}

struct Residuals : Eigen::DenseFunctor<double> {
  const NsData& d;
  LawSpec spec;
  Layout L;
  std::vector<double> sqrt_w, y;
  Residuals(const NsData& data, const LawSpec& sp, const Layout& lay)
      : Eigen::DenseFunctor<double>(lay.n, static_cast<int>(data.points.size())),
        d(data), spec(sp), L(lay) {
    for (const auto& p : d.points) {
      sqrt_w.push_back(std::sqrt(p.weight));
      y.push_back(std::log(p.n));
    }
  }
  int operator()(const Eigen::VectorXd& th, Eigen::VectorXd& f) const {
    const Internal q = internal_of(L, spec, th);
    for (std::size_t i = 0; i < d.points.size(); ++i)
      f[i] = sqrt_w[i] * (point_log_and_grad(L, spec, q, d.points[i], nullptr) - y[i]);
    return 0;
  }
  int df(const Eigen::VectorXd& th, Eigen::MatrixXd& J) const {
    const Internal q = internal_of(L, spec, th);
    Eigen::VectorXd g;
    for (std::size_t i = 0; i < d.points.size(); ++i) {
      point_log_and_grad(L, spec, q, d.points[i], &g);
      J.row(i) = sqrt_w[i] * g.transpose();
    }
    return 0;
  }
};

const char* lm_status_text(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case RelativeReductionTooSmall: return "relative reduction of the residual below ftol";
    case RelativeErrorTooSmall: return "relative change of the parameters below xtol";
    case RelativeErrorAndReductionTooSmall: return "ftol and xtol reached";
    case CosinusTooSmall: return "gradient orthogonal to the residuals";
    case TooManyFunctionEvaluation: return "too many function evaluations";
    case FtolTooSmall: return "ftol too small: no further reduction possible";
    case XtolTooSmall: return "xtol too small: no further improvement possible";
    case GtolTooSmall: return "gtol too small";
    case ImproperInputParameters: return "improper input (fewer points than parameters?)";
    default: return "not finished";
  }
}

bool lm_converged(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  return s == RelativeReductionTooSmall || s == RelativeErrorTooSmall ||
         s == RelativeErrorAndReductionTooSmall || s == CosinusTooSmall || s == FtolTooSmall ||
         s == XtolTooSmall || s == GtolTooSmall;
}

std::vector<std::string> physical_names(const LawSpec& spec) {
  std::vector<std::string> n{"lnC1"};
  if (spec.law == Law::eq3_2) {
    n.insert(n.end(), {"alpha", "s_f"});
    if (spec.intermediate) n.insert(n.end(), {"lnC2", "s_i"});
  } else {
    n.push_back("beta");
    if (spec.intermediate) n.insert(n.end(), {"lnC2", "alpha", "s_i"});
  }
  if (spec.boulders) n.insert(n.end(), {"lnC3", "s_b"});
  return n;
}

double get(const LawParams& p, const std::string& name) {
  if (name == "lnC1") return p.lnC1;
  if (name == "lnC2") return p.lnC2;
  if (name == "lnC3") return p.lnC3;
  if (name == "alpha") return p.alpha;
  if (name == "beta") return p.beta;
  if (name == "s_f") return p.s_f;
  if (name == "s_i") return p.s_i;
  return p.s_b;
}
void set(LawParams& p, const std::string& name, double v) {
  if (name == "lnC1") p.lnC1 = v;
  else if (name == "lnC2") p.lnC2 = v;
  else if (name == "lnC3") p.lnC3 = v;
  else if (name == "alpha") p.alpha = v;
  else if (name == "beta") p.beta = v;
  else if (name == "s_f") p.s_f = v;
  else if (name == "s_i") p.s_i = v;
  else p.s_b = v;
}

// Amplitudes for given shape parameters by linear least squares of the relative misfit
// Σ w (Σ_j C_j T_j(s)/n − 1)²; the terms are linear in C, so any grid point of the shape
// parameters gets sensible amplitudes. Returns false when no positive solution exists.
bool seed_amplitudes(const LawSpec& spec, LawParams& p, const NsData& d) {
  LawParams unit = p;
  unit.lnC1 = 0;
  unit.lnC2 = spec.intermediate ? 0 : NAN;
  unit.lnC3 = spec.boulders ? 0 : NAN;
  const int nt = 1 + spec.intermediate + spec.boulders;
  const int N = static_cast<int>(d.points.size());
  // Column scaling in log space keeps the design matrix representable.
  std::vector<std::array<double, 3>> lt(N);
  double colmax[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int k = 0; k < N; ++k) {
    const TermLogs t = term_logs(spec, unit, d.points[k].s);
    const double ln_n = std::log(d.points[k].n);
    lt[k] = {t.fines - ln_n, t.intermediate - ln_n, t.boulders - ln_n};
    for (int j = 0; j < 3; ++j) colmax[j] = std::max(colmax[j], lt[k][j]);
  }
  Eigen::MatrixXd A(N, nt);
  Eigen::VectorXd b(N);
  for (int k = 0; k < N; ++k) {
    const double sw = std::sqrt(d.points[k].weight);
    int c = 0;
    for (int j = 0; j < 3; ++j) {
      if ((j == 1 && !spec.intermediate) || (j == 2 && !spec.boulders)) continue;
      A(k, c++) = sw * std::exp(lt[k][j] - colmax[j]);
    }
    b[k] = sw;
  }
  const Eigen::VectorXd C = A.colPivHouseholderQr().solve(b);
  if (!C.allFinite()) return false;
  const double cmax = C.maxCoeff();
  if (!(cmax > 0)) return false;
  int c = 0;
  for (int j = 0; j < 3; ++j) {
    if ((j == 1 && !spec.intermediate) || (j == 2 && !spec.boulders)) continue;
    const double lnC = std::log(std::max(C[c], cmax * 1e-6)) - colmax[j];
    if (j == 0) p.lnC1 = lnC;
    if (j == 1) p.lnC2 = lnC;
    if (j == 2) p.lnC3 = lnC;
    ++c;
  }
  return std::isfinite(p.lnC1);
}

}  // namespace

const char* law_name(Law law) { return law == Law::eq3_1 ? "eq3_1" : "eq3_2"; }

std::string spec_name(const LawSpec& s) {
  std::string n = law_name(s.law);
  n += s.law == Law::eq3_1 ? ":crushing" : ":fines";
  if (s.intermediate) n += "+intermediate";
  if (s.boulders) n += "+boulders";
  return n;
}

int n_params(const LawSpec& spec) { return layout_of(spec).n; }

double TermLogs::total() const {
  const double mx = std::max({fines, intermediate, boulders});
  if (!std::isfinite(mx)) return mx;
  return mx + std::log(std::exp(fines - mx) + std::exp(intermediate - mx) +
                       std::exp(boulders - mx));
}

LawParams to_physical(const LawSpec& spec, const Eigen::VectorXd& th) {
  const Layout L = layout_of(spec);
  const Internal q = internal_of(L, spec, th);
  LawParams p;
  p.lnC1 = q.lnC1;
  if (L.a >= 0) p.alpha = q.alpha;
  if (spec.law == Law::eq3_1) p.beta = q.beta;
  if (spec.law == Law::eq3_2) p.s_f = 1 / q.inv_sf;
  if (L.lnC2 >= 0) {
    p.lnC2 = q.lnC2;
    p.s_i = 1 / q.inv_si;
  }
  if (L.lnC3 >= 0) {
    p.lnC3 = q.lnC3;
    p.s_b = 1 / q.inv_sb;
  }
  return p;
}

Eigen::VectorXd from_physical(const LawSpec& spec, const LawParams& p) {
  const Layout L = layout_of(spec);
  Eigen::VectorXd th = Eigen::VectorXd::Zero(L.n);
  th[L.lnC1] = p.lnC1;
  if (L.a >= 0) th[L.a] = std::log(p.alpha);
  if (spec.law == Law::eq3_2) {
    th[L.lsf] = std::log(p.s_f);
    if (L.v >= 0) th[L.v] = std::log(std::max(std::log(p.s_i / p.s_f), 1e-5));
  } else if (L.u >= 0) {
    th[L.u] = std::log(std::max(p.beta - p.alpha, 1e-5));
    th[L.lsi] = std::log(p.s_i);
  } else {
    th[L.bb] = std::log(p.beta);
  }
  if (L.lnC2 >= 0) th[L.lnC2] = p.lnC2;
  if (L.lnC3 >= 0) {
    th[L.lnC3] = p.lnC3;
    th[L.lsb] = std::log(p.s_b);
  }
  return th;
}

TermLogs term_logs(const LawSpec& spec, const LawParams& p, double s) {
  const Layout L = layout_of(spec);
  const Internal q = internal_of(L, spec, from_physical(spec, p));
  double Lt[3];
  terms_with_grad(L, spec, q, s, Lt, nullptr, nullptr, nullptr);
  return {Lt[0], Lt[1], Lt[2]};
}

double model_log_at(const LawSpec& spec, const LawParams& params, const NsPoint& pt) {
  const Layout L = layout_of(spec);
  const Internal q = internal_of(L, spec, from_physical(spec, params));
  return point_log_and_grad(L, spec, q, pt, nullptr);
}

LawFit fit_law(const NsData& data, const LawSpec& spec, const Seeds& sd) {
  const Layout L = layout_of(spec);
  LawFit best;
  best.spec = spec;
  best.n_points = static_cast<int>(data.points.size());
  best.n_params = L.n;
  best.param_names = physical_names(spec);
  const int N = best.n_points, P = L.n;
  if (N < P + 3) {
    best.status_text = "too few points: " + std::to_string(N) + " for " + std::to_string(P) +
                       " parameters (need ≥ " + std::to_string(P + 3) + ")";
    return best;
  }
  // Starting points: combinations around the straight-line estimates.
  std::vector<LawParams> starts;
  const double Cf = std::exp(sd.lnC_fine), Ci = std::exp(sd.lnC_inter);
  for (double fsf : {0.3, 1.0, 3.0}) {
    for (double fsi : {0.5, 2.0}) {
      LawParams p;
      p.alpha = std::clamp(sd.alpha, 1.05, 3.0);
      p.lnC2 = sd.lnC_inter;
      p.s_i = std::max(sd.s_inter_end * fsi, sd.s_break * 2);
      if (spec.law == Law::eq3_2) {
        p.lnC1 = Cf > 1.2 * Ci ? std::log(Cf - Ci) : sd.lnC_fine;
        p.s_f = sd.s_break * fsf;
        if (!spec.intermediate) p.s_f = std::max(p.s_f, sd.s_inter_end * fsi);
      } else {
        p.lnC1 = sd.lnC_fine;
        p.beta = std::max(sd.beta, p.alpha + 0.1 * fsf);
        if (!spec.intermediate) p.beta = std::clamp(sd.beta * std::sqrt(fsf), 1.05, 4.0);
      }
      p.s_b = sd.s_max * (fsi < 1 ? 0.3 : 1.0);
      p.lnC3 = sd.ln_n_at_max + sd.s_max / p.s_b - 1;
      starts.push_back(p);
    }
  }
  // A fines term with no cut-off inside the data (Table IV at p0 = -0.2).
  if (spec.law == Law::eq3_2) {
    LawParams p = starts.front();
    p.s_f = sd.s_max * 100;
    p.lnC1 = sd.lnC_fine;
    p.lnC2 = sd.lnC_inter - 2;
    starts.push_back(p);
  }
  Residuals fun(data, spec, L);
  // Grid over the shape parameters across the data range, amplitudes by linear least squares;
  // the best few grid points join the straight-line seeds as LM starts.
  {
    const double L0 = std::log(data.points.front().s), L1 = std::log(data.points.back().s);
    auto at = [&](double f) { return std::exp(L0 + (L1 - L0) * f); };
    std::vector<std::pair<double, LawParams>> grid;
    const std::vector<double> alphas{5.0 / 3, std::clamp(sd.alpha, 1.05, 3.0)};
    const std::vector<double> betas = spec.law == Law::eq3_1 ? std::vector<double>{2.0, 2.5, 3.2}
                                                              : std::vector<double>{NAN};
    const std::vector<double> sfs = spec.law == Law::eq3_2 ? std::vector<double>{0.1, 0.2, 0.35, 0.5}
                                                            : std::vector<double>{NAN};
    const std::vector<double> sis = spec.intermediate ? std::vector<double>{0.3, 0.5, 0.7, 0.9}
                                                      : std::vector<double>{NAN};
    const std::vector<double> sbs = spec.boulders ? std::vector<double>{0.7, 0.85, 1.0}
                                                  : std::vector<double>{NAN};
    Eigen::VectorXd f(N);
    for (double a : alphas)
      for (double be : betas)
        for (double ff : sfs)
          for (double fi : sis)
            for (double fb : sbs) {
              LawParams p;
              p.alpha = a;
              p.beta = be;
              p.s_f = spec.law == Law::eq3_2 ? at(ff) : NAN;
              if (spec.law == Law::eq3_2 && !spec.intermediate) p.s_f = at(ff + 0.4);
              p.s_i = at(fi);
              p.s_b = at(fb);
              if (spec.law == Law::eq3_2 && spec.intermediate && !(p.s_i > p.s_f * 1.5)) continue;
              if (spec.law == Law::eq3_1 && spec.intermediate && !(p.beta > p.alpha)) continue;
              if (!spec.intermediate) {
                p.alpha = spec.law == Law::eq3_2 ? a : NAN;
                if (spec.law == Law::eq3_1) p.beta = be;
              }
              if (!seed_amplitudes(spec, p, data)) continue;
              const Eigen::VectorXd th = from_physical(spec, p);
              if (!th.allFinite()) continue;
              fun(th, f);
              const double c = f.squaredNorm();
              if (std::isfinite(c)) grid.emplace_back(c, p);
            }
    std::sort(grid.begin(), grid.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < grid.size() && i < 4; ++i) starts.push_back(grid[i].second);
  }
  double best_wssr = std::numeric_limits<double>::infinity();
  for (const auto& p0 : starts) {
    Eigen::VectorXd th = from_physical(spec, p0);
    if (!th.allFinite()) continue;
    Eigen::LevenbergMarquardt<Residuals> lm(fun);
    lm.setMaxfev(400 * (P + 1));
    lm.setXtol(1e-10);
    lm.setFtol(1e-12);
    const auto status = lm.minimize(th);
    Eigen::VectorXd f(N);
    fun(th, f);
    const double wssr = f.squaredNorm();
    ++best.n_starts;
    if (!std::isfinite(wssr)) continue;
    // Prefer converged runs; among them the lowest residual.
    const bool conv = lm_converged(status);
    if ((conv && !best.converged) || (conv == best.converged && wssr < best_wssr)) {
      best_wssr = wssr;
      best.converged = conv;
      best.status_text = lm_status_text(status);
      best.theta = th;
    }
  }
  if (!std::isfinite(best_wssr)) {
    if (best.status_text.empty()) best.status_text = "no start gave finite residuals";
    return best;
  }
  best.usable = true;
  best.params = to_physical(spec, best.theta);
  best.wssr = best_wssr;
  double sw = 0, swy = 0;
  for (const auto& p : data.points) {
    sw += p.weight;
    swy += p.weight * std::log(p.n);
  }
  const double ybar = swy / sw;
  double sst = 0;
  for (const auto& p : data.points) sst += p.weight * std::pow(std::log(p.n) - ybar, 2);
  best.r2 = sst > 0 ? 1 - best_wssr / sst : 1;
  best.adj_r2 = 1 - (1 - best.r2) * (N - 1.0) / (N - P - 1.0);
  best.residual_sd = std::sqrt(best_wssr / (N - P));
  const double K = P + 1;  // + the residual variance
  best.aicc = N * std::log(std::max(best_wssr, 1e-300) / N) + 2 * K + 2 * K * (K + 1) / (N - K - 1);

  // Covariance from the Jacobian: s² (JᵀJ)⁻¹ in θ, then the delta method to physical values.
  Eigen::MatrixXd J(N, P);
  fun.df(best.theta, J);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(JtJ);
  const double lmax = es.eigenvalues().maxCoeff();
  const double lmin = es.eigenvalues().minCoeff();
  const auto names = best.param_names;
  if (!(lmax > 0) || !(lmin > lmax * 1e-14)) {
    best.warnings.push_back(spec_name(spec) +
                            ": Jacobian is (nearly) singular; standard errors are not available "
                            "and some parameter is not identifiable from these data");
    best.correlation = Eigen::MatrixXd();
    return best;
  }
  const Eigen::MatrixXd cov_th = es.eigenvectors() *
                                 es.eigenvalues().cwiseInverse().asDiagonal() *
                                 es.eigenvectors().transpose() * (best.residual_sd * best.residual_sd);
  if (L.u >= 0) {
    const double eu = std::exp(best.theta[L.u]);
    best.beta_minus_alpha = eu;
    best.beta_minus_alpha_err = eu * std::sqrt(std::max(cov_th(L.u, L.u), 0.0));
  }
  // Jacobian of the physical map by central differences.
  Eigen::MatrixXd G(names.size(), P);
  for (int k = 0; k < P; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(best.theta[k]));
    Eigen::VectorXd tp = best.theta, tm = best.theta;
    tp[k] += h;
    tm[k] -= h;
    const LawParams pp = to_physical(spec, tp), pm = to_physical(spec, tm);
    for (std::size_t r = 0; r < names.size(); ++r)
      G(r, k) = (get(pp, names[r]) - get(pm, names[r])) / (2 * h);
  }
  const Eigen::MatrixXd cov = G * cov_th * G.transpose();
  best.correlation = Eigen::MatrixXd::Zero(names.size(), names.size());
  for (std::size_t r = 0; r < names.size(); ++r) {
    const double e = std::sqrt(std::max(cov(r, r), 0.0));
    set(best.errors, names[r], std::isfinite(e) ? e : NAN);
    for (std::size_t c = 0; c < names.size(); ++c)
      best.correlation(r, c) = cov(r, c) / std::sqrt(cov(r, r) * cov(c, c));
  }
  return best;
}

MassFractions mass_fractions(const LawSpec& spec, const LawParams& p, double s_lo, double s_hi) {
  MassFractions m;
  if (!(s_lo > 0 && s_hi > s_lo)) return m;
  // Simpson in t = ln s of s² n_term(s).
  const int n = 2000;
  const double t0 = std::log(s_lo), t1 = std::log(s_hi), h = (t1 - t0) / n;
  double acc[3] = {0, 0, 0};
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * h, s = std::exp(t);
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    const TermLogs tl = term_logs(spec, p, s);
    acc[0] += w * std::exp(tl.fines + 2 * t);
    acc[1] += w * std::exp(tl.intermediate + 2 * t);
    acc[2] += w * std::exp(tl.boulders + 2 * t);
  }
  const double tot = acc[0] + acc[1] + acc[2];
  if (!(tot > 0) || !std::isfinite(tot)) return m;
  m.fines = acc[0] / tot;
  m.intermediate = spec.intermediate ? acc[1] / tot : NAN;
  m.boulders = spec.boulders ? acc[2] / tot : NAN;
  return m;
}

}  // namespace brisance::analysis
