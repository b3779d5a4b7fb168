#include "studies/bracket_search.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <tuple>

namespace pstac::studies {

Evaluation summarize(double x, std::vector<double> replicates) {
  Evaluation e;
  e.x = x;
  e.replicates = std::move(replicates);
  const std::size_t n = e.replicates.size();
  if (n == 0) return e;
  double s = 0.0;
  for (double v : e.replicates) s += v;
  e.mean = s / static_cast<double>(n);
  if (n > 1) {
    double ss = 0.0;
    for (double v : e.replicates) ss += (v - e.mean) * (v - e.mean);
    e.stderr_mean = std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
  }
  return e;
}

SearchResult bracket_search(const SearchSettings& s,
                            const std::function<Evaluation(double)>& evaluate) {
  if (!(s.hi > s.lo)) throw InputError("calibration bracket needs hi > lo");
  if (!(s.tolerance > 0.0)) throw InputError("calibration tolerance must be > 0");
  if (s.max_evaluations < 2) throw InputError("calibration needs at least 2 evaluations");
  SearchResult r;
  auto run = [&](double x) {
    Evaluation e = evaluate(x);
    e.x = x;
    r.history.push_back(e);
    if (r.history.size() == 1 || std::abs(e.mean - s.target) < std::abs(r.best.mean - s.target)) {
      r.best = e;
      r.x = x;
    }
    return e;
  };
  auto done = [&](const Evaluation& e) { return std::abs(e.mean - s.target) <= s.tolerance; };

  Evaluation a = run(s.lo);
  if (done(a)) {
    r.converged = true;
    r.message = "lower bracket end within tolerance";
    return r;
  }
  Evaluation b = run(s.hi);
  if (done(b)) {
    r.converged = true;
    r.message = "upper bracket end within tolerance";
    return r;
  }
  const double ga = a.mean - s.target, gb = b.mean - s.target;
  if (ga * gb > 0.0) {
    r.message = fmt::format("target {:.4g} not bracketed: {:.4g} at {:.4g}, {:.4g} at {:.4g}",
                            s.target, a.mean, a.x, b.mean, b.x);
    return r;
  }
  // Illinois variant of regula falsi: the misfits fa, fb used by the secant are those of the
  // bracket ends, except that an end kept twice in a row has its misfit halved, so that a
  // curved (e.g. saturating) response does not pull every new point towards the same end.
  double fa = ga, fb = gb;
  int kept = 0; // +1: a was kept last time, -1: b was
  while (static_cast<int>(r.history.size()) < s.max_evaluations) {
    const double w = b.x - a.x;
    if (s.x_resolution > 0.0 && std::abs(w) < s.x_resolution) {
      r.message = fmt::format("bracket [{:.4g}, {:.4g}] narrower than the resolution {:.4g} "
                              "without reaching the tolerance (noise larger than tolerance?)",
                              a.x, b.x, s.x_resolution);
      return r;
    }
    double x = a.x - fa * w / (fb - fa);
    x = std::clamp(x, a.x + 0.1 * w, b.x - 0.1 * w);
    const Evaluation e = run(x);
    if (done(e)) {
      r.converged = true;
      r.message = fmt::format("within tolerance after {} evaluations", r.history.size());
      return r;
    }
    const double fe = e.mean - s.target;
    if (fe * (a.mean - s.target) > 0.0) {
      a = e;
      fa = fe;
      if (kept == -1) fb *= 0.5;
      kept = -1;
    } else {
      b = e;
      fb = fe;
      if (kept == 1) fa *= 0.5;
      kept = 1;
    }
  }
  r.message = fmt::format("no evaluation within tolerance after {} evaluations", r.history.size());
  return r;
}

CoupledResult
coupled_band_search(double t1, double t2, double tol, double res, int steps, double xa,
                    Evaluation a1, Evaluation a2, double xb, double b1,
                    const std::function<std::pair<Evaluation, Evaluation>(double)>& evaluate) {
  CoupledResult r;
  for (int k = 0; k < steps; ++k) {
    const double w = xb - xa;
    if (!(w > res)) {
      r.message = fmt::format("band [{:.4g}, {:.4g}] narrower than the resolution", xa, xb);
      return r;
    }
    CoupledStep st;
    st.aim = 0.5 * (t1 + t2 + (a1.mean - a2.mean));
    st.x = b1 > a1.mean ? xa + (st.aim - a1.mean) / (b1 - a1.mean) * w : xa + 0.5 * w;
    st.x = std::clamp(st.x, xa + 0.1 * w, xb - 0.1 * w);
    std::tie(st.r1, st.r2) = evaluate(st.x);
    st.r1.x = st.r2.x = st.x;
    r.steps.push_back(st);
    const bool ok1 = std::abs(st.r1.mean - t1) <= tol, ok2 = std::abs(st.r2.mean - t2) <= tol;
    if (ok1 && ok2) {
      r.converged = true;
      r.message = fmt::format("both within tolerance at {:.4g} after {} step(s)", st.x, k + 1);
      return r;
    }
    if (st.r1.mean > t1 + tol || st.r2.mean > t2 + tol) {
      xb = st.x;
      b1 = st.r1.mean;
    } else {
      xa = st.x;
      a1 = st.r1;
      a2 = st.r2;
    }
  }
  r.message = fmt::format("no point met both targets in {} step(s)", steps);
  return r;
}

} // namespace pstac::studies
