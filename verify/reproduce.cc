#include "verify/reproduce.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "bounds/errors.h"
#include "clf/registry.h"
#include "verify/paper_tables.h"

namespace fbv::verify {

namespace {

using Key = std::tuple<int, double, double, double>;

Key KeyOf(Method m, double delta, double ebar, double qbar) {
  return {static_cast<int>(m), delta, ebar, qbar};
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
}

std::string HorizonText(double T) {
  std::ostringstream os;
  os << T;
  return os.str();
}

}  // namespace

std::string InitialKindName(InitialKind kind) {
  return kind == InitialKind::kRandom ? "random" : "fixed";
}

InitialKind ParseInitialKind(const std::string& name) {
  if (name == "random") return InitialKind::kRandom;
  if (name == "fixed") return InitialKind::kFixed;
  throw bounds::UsageError("--initial must be random or fixed, not '" + name + "'");
}

std::string CanonicalSetupName(const ReproduceSetup& s) {
  return InitialKindName(s.initial) + "/T" + HorizonText(s.T) + "/" + MetricMeanName(s.metric.mean) +
         "/" + MetricTimeName(s.metric.time) + "/" + (s.noise_on_sphere ? "sphere" : "ball");
}

std::vector<ReproduceSetup> NamedSetups() {
  ReproduceSetup documented;
  documented.name = "documented";
  documented.description =
      "docs/theory.md 6.3: 20 seeded random states of norm S (state 0 the paper's), T = 20, "
      "M = |mean x(T)|, D = |std x(T)|, noise uniform in the ball";
  ReproduceSetup paper_state = documented;
  paper_state.name = "paper-state";
  paper_state.initial = InitialKind::kFixed;
  paper_state.description =
      "as documented, but all runs from the paper's state (-1, 0.5, 0.2, 0.1, 0.1), which defines S";
  ReproduceSetup fitted = documented;
  fitted.name = "fitted";
  fitted.initial = InitialKind::kFixed;
  fitted.T = 10;
  fitted.metric = {MetricMean::kMeanOfNorms, MetricTime::kTimeAverage};
  fitted.noise_on_sphere = false;
  fitted.description =
      "tied best of the 64 candidates of the fit, with the most claims (docs/reproduction.md 2): all runs from "
      "the paper's state, T = 10, M and D the mean and std of |x^i(t)| averaged over the samples "
      "of [0, T], noise uniform in the ball";
  return {documented, paper_state, fitted};
}

ReproduceSetup SetupByName(const std::string& name) {
  std::string aliases;
  for (const ReproduceSetup& s : NamedSetups()) {
    if (s.name == name) return s;
    aliases += (aliases.empty() ? "" : ", ") + s.name;
  }
  // Canonical form INITIAL/T<T>/MEAN/TIME/NOISE.
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(name);
  while (std::getline(in, part, '/')) parts.push_back(part);
  const std::string usage = "unknown setup '" + name + "' (expected one of " + aliases +
                            ", or INITIAL/T<T>/MEAN/TIME/NOISE such as "
                            "fixed/T40/mean-of-norms/final/sphere)";
  if (parts.size() != 5 || parts[1].size() < 2 || parts[1][0] != 'T') throw bounds::UsageError(usage);
  ReproduceSetup s;
  try {
    s.initial = ParseInitialKind(parts[0]);
    s.metric.mean = ParseMetricMean(parts[2]);
    s.metric.time = ParseMetricTime(parts[3]);
  } catch (const bounds::UsageError&) {
    throw bounds::UsageError(usage);
  }
  std::size_t used = 0;
  try {
    s.T = std::stod(parts[1].substr(1), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != parts[1].size() - 1 || !(s.T > 0) || !std::isfinite(s.T)) throw bounds::UsageError(usage);
  if (parts[4] != "ball" && parts[4] != "sphere") throw bounds::UsageError(usage);
  s.noise_on_sphere = parts[4] == "sphere";
  s.name = CanonicalSetupName(s);
  s.description = "candidate setup " + s.name;
  return s;
}

std::vector<Claim> EvaluateClaims(const std::vector<ReproduceCell>& cells) {
  std::map<Key, const ReproduceCell*> at;
  std::vector<double> deltas, levels;
  for (const ReproduceCell& c : cells) {
    at[KeyOf(c.method, c.delta, c.ebar, c.qbar)] = &c;
    if (std::find(deltas.begin(), deltas.end(), c.delta) == deltas.end()) deltas.push_back(c.delta);
    if (std::find(levels.begin(), levels.end(), c.ebar) == levels.end()) levels.push_back(c.ebar);
  }
  std::sort(levels.begin(), levels.end());
  const auto get = [&](Method m, double d, double e, double q) -> const ReproduceCell* {
    auto it = at.find(KeyOf(m, d, e, q));
    return it == at.end() ? nullptr : it->second;
  };
  std::vector<Claim> claims;
  const auto tally = [](Claim& claim, bool ours, bool paper, bool has_paper) {
    ++claim.of;
    claim.ours_count += ours;
    claim.paper_count += has_paper && paper;
  };
  const auto finish = [](Claim& c) {
    c.ours_holds = c.of > 0 && c.ours_count == c.of;
    c.paper_holds = c.of > 0 && c.paper_count == c.of;
  };
  const double big = levels.empty() ? 1.0 : levels.back();
  const double dmax = deltas.empty() ? 0.5 : *std::max_element(deltas.begin(), deltas.end());
  const double dmin = deltas.empty() ? 0.25 : *std::min_element(deltas.begin(), deltas.end());

  {  // OBC best at the larger delta with large noise.
    Claim c{"obc_best_large_noise",
            "OBC has the smallest M at delta = " + Num(dmax) + " when ebar or qbar is " + Num(big)};
    for (double e : levels)
      for (double q : levels) {
        if (e != big && q != big) continue;
        const auto *o = get(Method::kObc, dmax, e, q), *d = get(Method::kDia, dmax, e, q),
                   *i = get(Method::kInfc, dmax, e, q);
        if (!o || !d || !i) continue;
        tally(c, o->M < std::min(d->M, i->M), o->paper_M < std::min(d->paper_M, i->paper_M), o->has_paper);
        c.evidence += "(e=" + Num(e) + ",q=" + Num(q) + ") ours OBC/DiA/InfC " + Num(o->M) + "/" + Num(d->M) +
                      "/" + Num(i->M) + " paper " + Num(o->paper_M) + "/" + Num(d->paper_M) + "/" +
                      Num(i->paper_M) + "; ";
      }
    finish(c);
    claims.push_back(c);
  }
  {  // DiA better than InfC for large ebar.
    Claim c{"dia_better_than_infc_large_ebar", "DiA has a smaller M than InfC when ebar = " + Num(big)};
    for (double d : deltas)
      for (double q : levels) {
        const auto *a = get(Method::kDia, d, big, q), *i = get(Method::kInfc, d, big, q);
        if (!a || !i) continue;
        tally(c, a->M < i->M, a->paper_M < i->paper_M, a->has_paper);
        c.evidence += "(d=" + Num(d) + ",q=" + Num(q) + ") ours DiA/InfC " + Num(a->M) + "/" + Num(i->M) +
                      " paper " + Num(a->paper_M) + "/" + Num(i->paper_M) + "; ";
      }
    finish(c);
    claims.push_back(c);
  }
  {  // Smaller delta better.
    Claim c{"smaller_delta_better", "M at delta = " + Num(dmin) + " is below M at delta = " + Num(dmax) +
                                        " (every method and noise cell)"};
    for (Method m : AllMethods())
      for (double e : levels)
        for (double q : levels) {
          const auto *s = get(m, dmin, e, q), *l = get(m, dmax, e, q);
          if (!s || !l || dmin == dmax) continue;
          tally(c, s->M < l->M, s->paper_M < l->paper_M, s->has_paper);
        }
    finish(c);
    c.evidence = "ours " + std::to_string(c.ours_count) + "/" + std::to_string(c.of) + ", paper " +
                 std::to_string(c.paper_count) + "/" + std::to_string(c.of);
    claims.push_back(c);
  }
  {  // InfC better than DiA for small ebar.
    Claim c{"infc_better_than_dia_small_ebar", "InfC has a smaller M than DiA when ebar < 0.1"};
    for (double d : deltas)
      for (double e : levels)
        for (double q : levels) {
          if (!(e < 0.1)) continue;
          const auto *a = get(Method::kDia, d, e, q), *i = get(Method::kInfc, d, e, q);
          if (!a || !i) continue;
          tally(c, i->M < a->M, i->paper_M < a->paper_M, a->has_paper);
        }
    finish(c);
    c.evidence = "ours " + std::to_string(c.ours_count) + "/" + std::to_string(c.of) + ", paper " +
                 std::to_string(c.paper_count) + "/" + std::to_string(c.of);
    claims.push_back(c);
  }
  {  // OBC best overall.
    Claim c{"obc_best_overall", "OBC has the smallest M of the three methods (every cell)"};
    for (double d : deltas)
      for (double e : levels)
        for (double q : levels) {
          const auto *o = get(Method::kObc, d, e, q), *a = get(Method::kDia, d, e, q),
                     *i = get(Method::kInfc, d, e, q);
          if (!o || !a || !i) continue;
          tally(c, o->M < std::min(a->M, i->M), o->paper_M < std::min(a->paper_M, i->paper_M), o->has_paper);
        }
    finish(c);
    c.evidence = "ours " + std::to_string(c.ours_count) + "/" + std::to_string(c.of) + ", paper " +
                 std::to_string(c.paper_count) + "/" + std::to_string(c.of);
    claims.push_back(c);
  }
  {  // Less noise, smaller M (monotone in ebar at fixed qbar, and in qbar at fixed ebar).
    Claim c{"less_noise_smaller_M", "M does not increase when ebar or qbar decreases (adjacent levels)"};
    for (Method m : AllMethods())
      for (double d : deltas)
        for (size_t a = 0; a + 1 < levels.size(); ++a)
          for (double other : levels) {
            const auto *e0 = get(m, d, levels[a], other), *e1 = get(m, d, levels[a + 1], other);
            if (e0 && e1) tally(c, e0->M <= e1->M, e0->paper_M <= e1->paper_M, e0->has_paper);
            const auto *q0 = get(m, d, other, levels[a]), *q1 = get(m, d, other, levels[a + 1]);
            if (q0 && q1) tally(c, q0->M <= q1->M, q0->paper_M <= q1->paper_M, q0->has_paper);
          }
    finish(c);
    c.evidence = "ours " + std::to_string(c.ours_count) + "/" + std::to_string(c.of) + ", paper " +
                 std::to_string(c.paper_count) + "/" + std::to_string(c.of);
    claims.push_back(c);
  }
  return claims;
}

ReproduceResult Reproduce(const ReproduceOptions& options,
                          const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<bounds::Problem> problem = clf::MakeProblem(options.problem);
  // Checked here: Simulate runs in the worker threads below, where an exception would terminate.
  for (double d : options.deltas) CheckSimulationHorizon(options.setup.T, d);
  if (options.runs < 1) throw bounds::UsageError("--runs must be at least 1");
  const ReproduceSetup& setup = options.setup;
  std::vector<Vec> fixed_states;
  if (setup.initial == InitialKind::kFixed) {
    Vec x0 = setup.x0;
    if (x0.size() == 0) {
      const auto paper = PaperInitialState(*problem);
      if (!paper)
        throw bounds::UsageError("--initial fixed needs --x0 for problem '" + problem->name() +
                                 "' (no paper state)");
      x0 = *paper;
    }
    if (x0.size() != problem->n())
      throw bounds::UsageError("--x0 has dimension " + std::to_string(x0.size()) + ", problem '" +
                               problem->name() + "' has " + std::to_string(problem->n()));
    fixed_states.assign(static_cast<size_t>(std::max(1, options.runs)), x0);
  }
  struct Job {
    Method method;
    double delta, ebar, qbar;
  };
  std::vector<Job> jobs;
  // Expensive methods first (DiA and InfC search in R^n), for load balance.
  for (Method m : {Method::kDia, Method::kInfc, Method::kObc})
    for (double d : options.deltas)
      for (double e : options.noise_levels)
        for (double q : options.noise_levels) jobs.push_back({m, d, e, q});
  ReproduceResult result;
  result.setup = setup;
  result.cells.resize(jobs.size());
  result.threads = std::max(1, options.threads);
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  const std::string cells_total = std::to_string(jobs.size());
  if (options.progress) {
    const auto runs = static_cast<std::uint64_t>(std::max(0, options.runs));
    options.progress->SetPhase("reproduce", jobs.size() * runs, "runs");
    options.progress->SetDetail("cells 0/" + cells_total);
  }
  const auto worker = [&] {
    for (int j = next++; j < static_cast<int>(jobs.size()); j = next++) {
      const Job& job = jobs[j];
      SimulationOptions so;
      so.method = job.method;
      so.controller.delta = job.delta;
      so.controller.r = options.r;
      so.controller.alpha = options.alpha;
      so.controller.path = SolverPath::kStructured;
      so.ebar = job.ebar;
      so.qbar = job.qbar;
      so.T = setup.T;
      so.runs = options.runs;
      so.initial_states = fixed_states;
      so.metric = setup.metric;
      so.noise_on_sphere = setup.noise_on_sphere;
      so.divergence_L = options.divergence_L;
      so.seed = options.seed;
      so.threads = 1;
      so.progress = options.progress;
      const SimulationResult sim = Simulate(*problem, so);
      ReproduceCell& cell = result.cells[j];
      cell.method = job.method, cell.delta = job.delta, cell.ebar = job.ebar, cell.qbar = job.qbar;
      cell.M = sim.M, cell.D = sim.D, cell.seconds_per_run = sim.seconds_per_run;
      for (const RunResult& run : sim.runs) {
        cell.diverged_runs += run.diverged;
        if (run.diverged) cell.diverged_at.push_back((static_cast<double>(run.samples.size()) - 1) * job.delta);
        cell.runs_L_increased += run.first_L_increase >= 0;
        cell.max_final_norm = std::max(cell.max_final_norm, run.final_norm);
      }
      if (const auto p = PaperTableValue(job.method, job.delta, job.ebar, job.qbar)) {
        cell.has_paper = true, cell.paper_M = p->M, cell.paper_D = p->D;
      }
      if (options.keep_curves) {
        cell.times = sim.times, cell.mean_norm = sim.mean_norm, cell.std_norm = sim.std_norm;
        cell.mean_of_norms = sim.mean_of_norms, cell.std_of_norms = sim.std_of_norms;
      }
      if (j == 0) result.integrator = sim.integrator;
      const int d = ++done;
      if (options.progress)
        options.progress->SetDetail("cells " + std::to_string(d) + "/" + cells_total);
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, static_cast<int>(jobs.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < result.threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  // Report the cells in the paper's order: method DiA, OBC, InfC; delta as given; ebar, qbar.
  std::stable_sort(result.cells.begin(), result.cells.end(), [](const auto& a, const auto& b) {
    return static_cast<int>(a.method) < static_cast<int>(b.method);
  });
  for (Method m : AllMethods())
    for (double d : options.deltas) {
      Table2Row row;
      row.method = m, row.delta = d;
      int count = 0;
      for (const ReproduceCell& c : result.cells)
        if (c.method == m && c.delta == d) row.seconds_per_run += c.seconds_per_run, ++count;
      if (count > 0) row.seconds_per_run /= count;
      if (const auto p = PaperSecondsPerRun(m, d)) {
        row.paper_seconds = *p;
        row.speedup = row.seconds_per_run > 0 ? *p / row.seconds_per_run : 0;
      }
      result.table2.push_back(row);
    }
  result.claims = EvaluateClaims(result.cells);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

SetupFit MeasureFit(const ReproduceSetup& setup, const std::vector<ReproduceCell>& cells) {
  SetupFit fit;
  fit.setup = setup;
  std::vector<double> em, ed;
  for (const ReproduceCell& c : cells) {
    if (!c.has_paper || !(c.paper_M > 0) || !(c.paper_D > 0)) continue;
    em.push_back(std::abs(c.M - c.paper_M) / c.paper_M);
    ed.push_back(std::abs(c.D - c.paper_D) / c.paper_D);
  }
  fit.cells = static_cast<int>(em.size());
  fit.median_rel_error_M = Median(em);
  fit.median_rel_error_D = Median(ed);
  fit.score = fit.median_rel_error_M + fit.median_rel_error_D;
  for (const Claim& c : EvaluateClaims(cells)) {
    ++fit.claims;
    fit.claims_holding += c.ours_holds;
    fit.claims_agreeing += c.ours_holds == c.paper_holds;
    fit.claim_cells_holding += c.ours_count;
    fit.claim_cells += c.of;
  }
  return fit;
}

std::vector<SetupFit> FitSetups(const FitOptions& options) {
  if (options.horizons.empty()) throw bounds::UsageError("the fit needs at least one horizon");
  const double longest = *std::max_element(options.horizons.begin(), options.horizons.end());
  std::vector<SetupFit> fits;
  for (InitialKind initial : options.initials)
    for (bool sphere : options.noise_on_sphere) {
      ReproduceOptions ro = options.base;
      ro.setup = ReproduceSetup{};
      ro.setup.initial = initial;
      ro.setup.T = longest;
      ro.setup.noise_on_sphere = sphere;
      ro.keep_curves = true;
      ro.progress = nullptr;
      ro.divergence_L = options.divergence_L;
      const ReproduceResult grid = Reproduce(ro);
      for (double T : options.horizons)
        for (MetricMean mean : options.means)
          for (MetricTime time : options.times) {
            ReproduceSetup setup = ro.setup;
            setup.T = T;
            setup.metric = {mean, time};
            setup.name = CanonicalSetupName(setup);
            setup.description = "candidate setup " + setup.name;
            std::vector<ReproduceCell> cells = grid.cells;
            for (ReproduceCell& c : cells) {
              const MetricValue v = EvaluateMetric(c.mean_norm, c.std_norm, c.mean_of_norms,
                                                   c.std_of_norms, setup.metric, T, c.delta);
              c.M = v.M, c.D = v.D;
            }
            fits.push_back(MeasureFit(setup, cells));
            for (const ReproduceCell& c : cells)
              for (double t : c.diverged_at) fits.back().diverged_runs += t <= T + 1e-9;
          }
    }
  std::stable_sort(fits.begin(), fits.end(), [](const SetupFit& a, const SetupFit& b) {
    if (a.score != b.score) return a.score < b.score;
    return a.claims_holding > b.claims_holding;
  });
  return fits;
}

}  // namespace fbv::verify
