#include "comms/network_fit.hpp"

#include <algorithm>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "base/errors.hpp"
#include "base/rng.hpp"
#include "comms/shifted_gamma.hpp"

namespace wmsim {

double FittedState::latency_sd() const { return std::sqrt(shape) * scale; }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxShape = 1e4;
// A responsibility below this leaves the message out of its state's latency fit (and so out of
// the support its shift must stay below).
constexpr double kMinWeight = 1e-6;

// The log density of a gamma of this shape and scale at y, with its constant terms
// lgamma(shape) and shape * log(scale) computed once by the caller (per state, not per message).
double log_gamma_pdf(double y, double shape, double scale, double lgamma_shape, double shape_log_scale) {
  if (!(y > 0.0)) return -kInf;
  return (shape - 1.0) * std::log(y) - y / scale - lgamma_shape - shape_log_scale;
}

// The weighted maximum-likelihood gamma of y = x - shift: shape k solves ln k - psi(k) = s with
// s = ln(mean y) - mean(ln y) (Minka's start, then Newton). Returns the mean log-likelihood per
// unit weight.
struct GammaFit {
  double shape, scale, mean_loglik;
};

GammaFit fit_gamma(double mean_y, double mean_log_y) {
  const double s = std::log(mean_y) - mean_log_y;
  double k = kMaxShape;
  if (s > 1e-12) {
    k = (3.0 - s + std::sqrt((s - 3.0) * (s - 3.0) + 24.0 * s)) / (12.0 * s);
    for (int it = 0; it < 50; ++it) {
      const double f = std::log(k) - boost::math::digamma(k) - s;
      const double df = 1.0 / k - boost::math::trigamma(k);
      const double next = k - f / df;
      const double k_new = next > 0.0 ? next : 0.5 * k;
      const bool done = std::abs(k_new - k) < 1e-12 * k;
      k = k_new;
      if (done) break;
    }
    k = std::min(k, kMaxShape);
  }
  const double theta = mean_y / k;
  const double ll = (k - 1.0) * mean_log_y - mean_y / theta - std::lgamma(k) - k * std::log(theta);
  return {k, theta, ll};
}

struct Observations {
  std::vector<double> x;  ///< latency, s; NaN when lost
  std::vector<char> lost;
  std::size_t delivered = 0;
};

class Em {
 public:
  Em(const Observations& obs, int k) : o_(obs), k_(k), n_(obs.x.size()) {
    const std::size_t nk = n_ * static_cast<std::size_t>(k_);
    alpha_.resize(nk);
    beta_.resize(nk);
    gamma_.resize(nk);
    emit_.resize(nk);
    scale_.resize(n_);
    xi_.resize(static_cast<std::size_t>(k_ * k_));
  }

  NetworkFit fit;  // the current parameters

  // Responsibilities from latency bands (cut points at the quantiles `cuts` of the delivered
  // latencies), losses shared out as `lost_share`; then a full M-step with the given
  // transitions.
  void start(const std::vector<double>& cuts, const std::vector<double>& lost_share, const std::vector<double>& a) {
    for (std::size_t t = 0; t < n_; ++t) {
      double* g = &gamma_[t * static_cast<std::size_t>(k_)];
      if (o_.lost[t]) {
        for (int j = 0; j < k_; ++j) g[j] = lost_share[static_cast<std::size_t>(j)];
        continue;
      }
      int band = 0;
      while (band + 1 < k_ && o_.x[t] >= cuts[static_cast<std::size_t>(band)]) ++band;
      for (int j = 0; j < k_; ++j) g[j] = j == band ? 1.0 : 0.0;
    }
    fit.states = k_;
    fit.state.assign(static_cast<std::size_t>(k_), {});
    fit.initial.assign(static_cast<std::size_t>(k_), 1.0 / k_);
    fit.transition = a;
    for (int j = 0; j < k_; ++j) fit.state[static_cast<std::size_t>(j)].latency_min = 0.0;
    m_step_states();
  }

  // One E-step and M-step; returns the log-likelihood of the parameters the E-step used.
  double iterate() {
    const double ll = e_step();
    m_step_chain();
    m_step_states();
    return ll;
  }

  double log_likelihood() { return e_step(); }

 private:
  double e_step() {
    const std::size_t K = static_cast<std::size_t>(k_);
    // Each state's terms that no message changes.
    state_terms_.resize(K);
    for (std::size_t j = 0; j < K; ++j) {
      const FittedState& s = fit.state[j];
      state_terms_[j] = {s.loss > 0.0 ? std::log(s.loss) : -kInf, s.loss < 1.0 ? std::log1p(-s.loss) : -kInf,
                         std::lgamma(s.shape), s.shape * std::log(s.scale)};
    }
    // Emissions, each row scaled by its largest (its log added back to the likelihood).
    double log_offset = 0.0;
    for (std::size_t t = 0; t < n_; ++t) {
      double* e = &emit_[t * K];
      double best = -kInf;
      for (std::size_t j = 0; j < K; ++j) {
        const FittedState& s = fit.state[j];
        const StateTerms& c = state_terms_[j];
        double le;
        if (o_.lost[t])
          le = c.log_loss;
        else
          le = c.log_keep + log_gamma_pdf(o_.x[t] - s.latency_min, s.shape, s.scale, c.lgamma_shape, c.shape_log_scale);
        e[j] = le;
        best = std::max(best, le);
      }
      if (!std::isfinite(best)) {
        // No state can give this message: an even floor keeps the passes finite.
        for (std::size_t j = 0; j < K; ++j) e[j] = 1e-300;
        log_offset += std::log(1e-300);
        continue;
      }
      for (std::size_t j = 0; j < K; ++j) e[j] = std::exp(e[j] - best);
      log_offset += best;
    }
    // Forward.
    double ll = log_offset;
    for (std::size_t t = 0; t < n_; ++t) {
      double* a = &alpha_[t * K];
      const double* e = &emit_[t * K];
      double c = 0.0;
      for (std::size_t j = 0; j < K; ++j) {
        double p;
        if (t == 0) {
          p = fit.initial[j];
        } else {
          p = 0.0;
          const double* prev = &alpha_[(t - 1) * K];
          for (std::size_t i = 0; i < K; ++i) p += prev[i] * fit.transition[i * K + j];
        }
        a[j] = p * e[j];
        c += a[j];
      }
      if (!(c > 0.0)) {
        for (std::size_t j = 0; j < K; ++j) a[j] = 1.0 / static_cast<double>(K);
        c = 1e-300;
      } else {
        for (std::size_t j = 0; j < K; ++j) a[j] /= c;
      }
      scale_[t] = c;
      ll += std::log(c);
    }
    // Backward, with the forward pass's scales.
    for (std::size_t j = 0; j < K; ++j) beta_[(n_ - 1) * K + j] = 1.0;
    for (std::size_t t = n_ - 1; t-- > 0;) {
      const double* bn = &beta_[(t + 1) * K];
      const double* en = &emit_[(t + 1) * K];
      double* b = &beta_[t * K];
      for (std::size_t i = 0; i < K; ++i) {
        double s = 0.0;
        for (std::size_t j = 0; j < K; ++j) s += fit.transition[i * K + j] * en[j] * bn[j];
        b[i] = s / scale_[t + 1];
      }
    }
    // Responsibilities and the expected transitions.
    std::fill(xi_.begin(), xi_.end(), 0.0);
    for (std::size_t t = 0; t < n_; ++t) {
      double* g = &gamma_[t * K];
      double sum = 0.0;
      for (std::size_t j = 0; j < K; ++j) sum += (g[j] = alpha_[t * K + j] * beta_[t * K + j]);
      for (std::size_t j = 0; j < K; ++j) g[j] = sum > 0.0 ? g[j] / sum : 1.0 / static_cast<double>(K);
      if (t == 0) continue;
      const double* prev = &alpha_[(t - 1) * K];
      const double* e = &emit_[t * K];
      const double* b = &beta_[t * K];
      for (std::size_t i = 0; i < K; ++i)
        for (std::size_t j = 0; j < K; ++j)
          xi_[i * K + j] += prev[i] * fit.transition[i * K + j] * e[j] * b[j] / scale_[t];
    }
    return ll;
  }

  void m_step_chain() {
    const std::size_t K = static_cast<std::size_t>(k_);
    for (std::size_t j = 0; j < K; ++j) fit.initial[j] = gamma_[j];
    for (std::size_t i = 0; i < K; ++i) {
      double row = 0.0;
      for (std::size_t j = 0; j < K; ++j) row += xi_[i * K + j];
      for (std::size_t j = 0; j < K; ++j)
        fit.transition[i * K + j] = row > 0.0 ? xi_[i * K + j] / row : (i == j ? 1.0 : 0.0);
    }
  }

  // Each state's loss and latency from the responsibilities.
  void m_step_states() {
    const std::size_t K = static_cast<std::size_t>(k_);
    for (std::size_t j = 0; j < K; ++j) {
      double w_all = 0.0, w_lost = 0.0, x_min = kInf;
      for (std::size_t t = 0; t < n_; ++t) {
        const double w = gamma_[t * K + j];
        w_all += w;
        if (o_.lost[t])
          w_lost += w;
        else if (w > kMinWeight)
          x_min = std::min(x_min, o_.x[t]);
      }
      FittedState& s = fit.state[j];
      s.loss = w_all > 0.0 ? w_lost / w_all : 0.0;
      if (!std::isfinite(x_min)) continue;  // a state of losses alone keeps its latency
      // The profile likelihood of the shift, by golden section on [0, x_min).
      const double hi = x_min * (1.0 - 1e-6);
      auto profile = [&](double c, GammaFit* out) {
        double w = 0.0, sy = 0.0, sly = 0.0;
        for (std::size_t t = 0; t < n_; ++t) {
          if (o_.lost[t]) continue;
          const double wt = gamma_[t * K + j];
          if (!(wt > kMinWeight)) continue;
          const double y = o_.x[t] - c;
          w += wt;
          sy += wt * y;
          sly += wt * std::log(y);
        }
        if (!(w > 0.0)) return -kInf;
        const GammaFit g = fit_gamma(sy / w, sly / w);
        if (out) *out = g;
        return g.mean_loglik * w;
      };
      double a = 0.0, b = hi;
      const double r = 0.5 * (std::sqrt(5.0) - 1.0);
      double c1 = b - r * (b - a), c2 = a + r * (b - a);
      double f1 = profile(c1, nullptr), f2 = profile(c2, nullptr);
      for (int it = 0; it < 32 && b - a > 1e-9 * (1.0 + hi); ++it) {
        if (f1 < f2) {
          a = c1;
          c1 = c2;
          f1 = f2;
          c2 = a + r * (b - a);
          f2 = profile(c2, nullptr);
        } else {
          b = c2;
          c2 = c1;
          f2 = f1;
          c1 = b - r * (b - a);
          f1 = profile(c1, nullptr);
        }
      }
      // The best of the bracket's middle and its ends (the maximum may sit at 0).
      double best_c = 0.5 * (a + b);
      GammaFit best{};
      double best_f = profile(best_c, &best);
      GammaFit at0{};
      if (const double f0 = profile(0.0, &at0); f0 > best_f) {
        best_c = 0.0;
        best = at0;
        best_f = f0;
      }
      // Never worse than the current shift: the conditional maximization must not lose likelihood.
      GammaFit cur{};
      if (s.latency_min < x_min) {
        if (const double fc = profile(s.latency_min, &cur); fc > best_f) {
          best_c = s.latency_min;
          best = cur;
        }
      }
      s.latency_min = best_c;
      s.shape = best.shape;
      s.scale = best.scale;
    }
  }

  const Observations& o_;
  int k_;
  std::size_t n_;
  std::vector<double> alpha_, beta_, gamma_, emit_, scale_, xi_;
  struct StateTerms {
    double log_loss, log_keep, lgamma_shape, shape_log_scale;
  };
  std::vector<StateTerms> state_terms_;
};

std::vector<double> stationary_of(const std::vector<double>& a, int k) {
  std::vector<double> p(static_cast<std::size_t>(k), 1.0 / k), q(p.size());
  for (int it = 0; it < 100000; ++it) {
    double diff = 0.0;
    for (int j = 0; j < k; ++j) {
      double s = 0.0;
      for (int i = 0; i < k; ++i) s += p[static_cast<std::size_t>(i)] * a[static_cast<std::size_t>(i * k + j)];
      q[static_cast<std::size_t>(j)] = s;
    }
    for (int j = 0; j < k; ++j)
      diff = std::max(diff, std::abs(q[static_cast<std::size_t>(j)] - p[static_cast<std::size_t>(j)]));
    p.swap(q);
    if (diff < 1e-15) break;
  }
  const double sum = std::accumulate(p.begin(), p.end(), 0.0);
  for (double& x : p) x /= sum;
  return p;
}

// The fit with its states ordered by mean latency.
NetworkFit ordered(NetworkFit f) {
  const int k = f.states;
  std::vector<int> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return f.state[static_cast<std::size_t>(a)].latency_mean() < f.state[static_cast<std::size_t>(b)].latency_mean();
  });
  NetworkFit g = f;
  for (int i = 0; i < k; ++i) {
    const auto oi = static_cast<std::size_t>(order[static_cast<std::size_t>(i)]);
    g.state[static_cast<std::size_t>(i)] = f.state[oi];
    g.initial[static_cast<std::size_t>(i)] = f.initial[oi];
    for (int j = 0; j < k; ++j)
      g.transition[static_cast<std::size_t>(i * k + j)] =
          f.transition[oi * static_cast<std::size_t>(k) + static_cast<std::size_t>(order[static_cast<std::size_t>(j)])];
  }
  g.stationary = stationary_of(g.transition, k);
  return g;
}

}  // namespace

NetworkFit fit_network(const NetworkTrace& trace, const NetworkFitOptions& options) {
  const int k = options.states;
  if (k < 1 || k > 4) throw InputError("--states: " + std::to_string(k) + " is out of range; allowed: 1 to 4");
  Observations obs;
  obs.x = trace.latency_s;
  obs.lost.resize(obs.x.size());
  std::vector<double> sorted;
  for (std::size_t t = 0; t < obs.x.size(); ++t) {
    obs.lost[t] = std::isnan(obs.x[t]) ? 1 : 0;
    if (!obs.lost[t]) sorted.push_back(obs.x[t]);
  }
  obs.delivered = sorted.size();
  if (obs.delivered == 0) throw InputError(trace.source + ": no delivered message; a fit needs latencies");
  if (obs.x.size() < static_cast<std::size_t>(20 * k))
    throw InputError(trace.source + ": " + std::to_string(obs.x.size()) + " messages are too few for " +
                     std::to_string(k) + " states; allowed: at least 20 per state");
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(obs.x.size());
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(sorted.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted.back();
  };

  Em em(obs, k);
  NetworkFit best;
  double best_ll = -kInf;
  int best_iterations = 0;
  for (int s = 0; s < std::max(1, options.starts); ++s) {
    Rng rng(options.seed, "network_fit/start/" + std::to_string(s));
    // Start 0: equal latency bands, losses shared evenly, sticky transitions; the others drawn.
    std::vector<double> cuts, share(static_cast<std::size_t>(k)), a(static_cast<std::size_t>(k * k));
    std::vector<double> q;
    for (int j = 1; j < k; ++j) q.push_back(s == 0 ? static_cast<double>(j) / k : rng.uniform(0.02, 0.98));
    std::sort(q.begin(), q.end());
    for (double qq : q) cuts.push_back(quantile(qq));
    double share_sum = 0.0;
    for (int j = 0; j < k; ++j) share_sum += share[static_cast<std::size_t>(j)] = s == 0 ? 1.0 : rng.uniform(0.05, 1.0);
    for (double& x : share) x /= share_sum;
    for (int i = 0; i < k; ++i) {
      const double stay = k == 1 ? 1.0 : s == 0 ? 0.9 : rng.uniform(0.5, 0.995);
      for (int j = 0; j < k; ++j)
        a[static_cast<std::size_t>(i * k + j)] = i == j ? stay : (1.0 - stay) / static_cast<double>(k - 1);
    }
    em.start(cuts, share, a);
    double ll = -kInf;
    int it = 0;
    for (; it < options.trial_iterations; ++it) ll = em.iterate();
    if (ll > best_ll) {
      best_ll = ll;
      best = em.fit;
      best_iterations = it;
    }
  }
  // The best start, on to convergence.
  em.fit = best;
  double ll = -kInf;
  bool converged = false;
  int it = best_iterations;
  for (; it < options.max_iterations; ++it) {
    // iterate() returns the likelihood before its own M-step: one step behind.
    const double next = em.iterate();
    if (std::abs(next - ll) < options.tolerance * n && it > best_iterations) {
      converged = true;
      ll = next;
      break;
    }
    ll = next;
  }
  NetworkFit f = em.fit;
  f.states = k;
  f.log_likelihood = em.log_likelihood();
  f.messages = obs.x.size();
  f.parameters = k * (k - 1) + (k - 1) + 4 * k;
  f.bic = -2.0 * f.log_likelihood + f.parameters * std::log(n);
  f.iterations = it;
  f.converged = converged;
  return ordered(f);
}

NetworkParams fitted_network_params(const NetworkFit& fit, double interval_s, std::string* note) {
  if (fit.states > 2) throw std::invalid_argument("fitted_network_params: the network model has at most 2 states");
  NetworkParams p;
  p.model = NetworkModel::hidden_markov;
  p.condition = NetworkCondition::custom;
  auto state_params = [](const FittedState& s) {
    LinkStateParams l;
    l.latency_min = s.latency_min;
    l.latency_mean = s.latency_mean();
    l.latency_sd = std::max(s.latency_sd(), 1e-9);
    l.loss = std::clamp(s.loss, 0.0, 1.0);
    return l;
  };
  p.good = state_params(fit.state[0]);
  if (fit.states == 1) {
    p.good_fraction = 1.0;
    p.bad = p.good;
    return p;
  }
  p.bad = state_params(fit.state[1]);
  const double f = fit.stationary[0];
  p.good_fraction = std::clamp(f, 0.0, 1.0);
  // A two-state chain in continuous time with rates lambda (good -> bad) and mu (bad -> good),
  // seen every interval: P(good -> bad) + P(bad -> good) = 1 - exp(-(lambda + mu) interval), and
  // mu = f (lambda + mu), so the mean bad dwell 1 / mu follows from the per-message chain.
  const double keep = 1.0 - fit.p(0, 1) - fit.p(1, 0);
  double dwell = 1e6;
  if (keep <= 0.0) {
    dwell = 1e-3;
    if (note) *note = "the fitted chain mixes faster than the messages come; mean_bad_dwell held at its least, 0.001 s";
  } else if (keep < 1.0 && f > 0.0) {
    const double rate_sum = -std::log(keep) / interval_s;
    dwell = 1.0 / (f * rate_sum);
  }
  p.mean_bad_dwell = std::clamp(dwell, 1e-3, 1e6);
  if (note && dwell > 1e6)
    *note = "the fitted chain hardly ever leaves its states; mean_bad_dwell held at its most, 1e6 s";
  return p;
}

double fitted_latency_cdf(const NetworkFit& fit, double x) {
  double num = 0.0, den = 0.0;
  for (int j = 0; j < fit.states; ++j) {
    const FittedState& s = fit.state[static_cast<std::size_t>(j)];
    const double w = fit.stationary[static_cast<std::size_t>(j)] * (1.0 - s.loss);
    const ShiftedGamma g{s.latency_min, s.shape, s.scale};
    num += w * g.cdf(x);
    den += w;
  }
  return den > 0.0 ? num / den : 0.0;
}

NetworkTrace simulate_fit(const NetworkFit& fit, std::size_t n, std::uint64_t seed) {
  Rng rng(seed, "network_fit/simulate");
  NetworkTrace t;
  t.source = "the fitted model";
  t.latency_s.reserve(n);
  const int k = fit.states;
  auto draw = [&](const double* p) {
    double u = rng.uniform(), acc = 0.0;
    for (int j = 0; j < k; ++j) {
      acc += p[j];
      if (u < acc) return j;
    }
    return k - 1;
  };
  int s = draw(fit.stationary.data());
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s = draw(&fit.transition[static_cast<std::size_t>(s * k)]);
    const FittedState& st = fit.state[static_cast<std::size_t>(s)];
    const bool lost = rng.uniform() < st.loss;
    const double lat = st.latency_min + rng.gamma(st.shape, st.scale);
    t.latency_s.push_back(lost ? std::numeric_limits<double>::quiet_NaN() : lat);
    t.line.push_back(i + 1);
  }
  return t;
}

namespace {

std::vector<double> autocorrelation(const std::vector<double>& x) {
  double sum = 0.0;
  std::size_t m = 0;
  for (double v : x)
    if (!std::isnan(v)) sum += v, ++m;
  std::vector<double> acf(kFitMaxLag, std::numeric_limits<double>::quiet_NaN());
  if (m < 2) return acf;
  const double mean = sum / static_cast<double>(m);
  double var = 0.0;
  for (double v : x)
    if (!std::isnan(v)) var += (v - mean) * (v - mean);
  var /= static_cast<double>(m);
  if (!(var > 0.0)) return acf;
  for (int lag = 1; lag <= kFitMaxLag; ++lag) {
    double c = 0.0;
    std::size_t pairs = 0;
    for (std::size_t t = 0; t + static_cast<std::size_t>(lag) < x.size(); ++t) {
      const double a = x[t], b = x[t + static_cast<std::size_t>(lag)];
      if (std::isnan(a) || std::isnan(b)) continue;
      c += (a - mean) * (b - mean);
      ++pairs;
    }
    if (pairs > 0) acf[static_cast<std::size_t>(lag - 1)] = c / static_cast<double>(pairs) / var;
  }
  return acf;
}

std::vector<double> loss_runs(const std::vector<double>& x, double* loss) {
  std::vector<double> bins(kFitLossRunBins, 0.0);
  std::size_t runs = 0, lost = 0, run = 0;
  for (std::size_t t = 0; t <= x.size(); ++t) {
    const bool l = t < x.size() && std::isnan(x[t]);
    lost += l;
    if (l) {
      ++run;
      continue;
    }
    if (run > 0) {
      ++bins[std::min<std::size_t>(run, kFitLossRunBins) - 1];
      ++runs;
    }
    run = 0;
  }
  for (double& b : bins) b = runs ? b / static_cast<double>(runs) : 0.0;
  *loss = x.empty() ? 0.0 : static_cast<double>(lost) / static_cast<double>(x.size());
  return bins;
}

double model_quantile(const NetworkFit& fit, double q) {
  double lo = 0.0, hi = 1.0;
  while (fitted_latency_cdf(fit, hi) < q && hi < 1e6) hi *= 2.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (fitted_latency_cdf(fit, mid) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

NetworkFitCheck check_fit(const NetworkTrace& trace, const NetworkFit& fit, std::uint64_t seed) {
  NetworkFitCheck c;
  std::vector<double> sorted;
  for (double v : trace.latency_s)
    if (!std::isnan(v)) sorted.push_back(v);
  std::sort(sorted.begin(), sorted.end());
  const double m = static_cast<double>(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = fitted_latency_cdf(fit, sorted[i]);
    c.ks = std::max({c.ks, std::abs(static_cast<double>(i + 1) / m - f), std::abs(static_cast<double>(i) / m - f)});
  }
  // The CDFs at 400 points across the trace's range.
  if (!sorted.empty()) {
    const double lo = sorted.front(), hi = sorted.back();
    for (int i = 0; i <= 400; ++i) {
      const double x = lo + (hi - lo) * i / 400.0;
      c.cdf_x.push_back(x);
      c.cdf_trace.push_back(static_cast<double>(std::upper_bound(sorted.begin(), sorted.end(), x) - sorted.begin()) /
                            m);
      c.cdf_model.push_back(fitted_latency_cdf(fit, x));
    }
    for (int p = 1; p <= 99; ++p) {
      const double q = p / 100.0;
      const double pos = q * (m - 1.0);
      const auto i = static_cast<std::size_t>(pos);
      const double fr = pos - static_cast<double>(i);
      c.qq_trace.push_back(i + 1 < sorted.size() ? sorted[i] * (1 - fr) + sorted[i + 1] * fr : sorted.back());
      c.qq_model.push_back(model_quantile(fit, q));
    }
  }
  c.simulated = std::max<std::size_t>(trace.rows(), 100000);
  const NetworkTrace sim = simulate_fit(fit, c.simulated, seed);
  c.acf_trace = autocorrelation(trace.latency_s);
  c.acf_model = autocorrelation(sim.latency_s);
  c.loss_runs_trace = loss_runs(trace.latency_s, &c.loss_trace);
  c.loss_runs_model = loss_runs(sim.latency_s, &c.loss_model);
  return c;
}

}  // namespace wmsim
