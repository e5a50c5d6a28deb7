#include "teleop/learning/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace teleop::learning {
namespace {

constexpr int kMaxWidth = 256;

/// A uniform double in [0, 1) from the generator's raw bits (fixed by the standard, unlike
/// std::uniform_real_distribution).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void standardise(const Eigen::MatrixXd& m, std::vector<double>& mean, std::vector<double>& scale) {
  const auto n = static_cast<double>(m.rows());
  mean.assign(static_cast<std::size_t>(m.cols()), 0.0);
  scale.assign(static_cast<std::size_t>(m.cols()), 0.0);
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    auto& mu = mean[static_cast<std::size_t>(j)];
    auto& sd = scale[static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < m.rows(); ++i) mu += m(i, j);
    mu /= n;
    for (Eigen::Index i = 0; i < m.rows(); ++i) sd += (m(i, j) - mu) * (m(i, j) - mu);
    sd = std::sqrt(sd / n);
    if (!(sd > 1e-12)) sd = 1.0;
  }
}

}  // namespace

void Mlp::predict(std::span<const double> in, std::span<double> out) const {
  double a[kMaxWidth];
  double z[kMaxWidth];
  const std::size_t n_in = inputs();
  for (std::size_t i = 0; i < n_in; ++i) a[i] = (in[i] - in_mean_[i]) / in_scale_[i];
  const std::size_t layers = w_.size();
  for (std::size_t l = 0; l < layers; ++l) {
    const auto fan_in = static_cast<std::size_t>(sizes_[l]);
    const auto fan_out = static_cast<std::size_t>(sizes_[l + 1]);
    const double* w = w_[l].data();
    std::copy(b_[l].begin(), b_[l].end(), z);
    for (std::size_t i = 0; i < fan_in; ++i) {
      for (std::size_t o = 0; o < fan_out; ++o) z[o] += w[i * fan_out + o] * a[i];
    }
    for (std::size_t o = 0; o < fan_out; ++o) a[o] = (l + 1 < layers) ? std::max(z[o], 0.0) : z[o];
  }
  for (std::size_t o = 0; o < outputs(); ++o) out[o] = a[o] * out_scale_[o] + out_mean_[o];
}

void Mlp::write(ModelWriter& w) const {
  std::vector<long long> sizes(sizes_.begin(), sizes_.end());
  w.record("mlp_layers", sizes);
  w.record("mlp_input_mean", in_mean_);
  w.record("mlp_input_scale", in_scale_);
  w.record("mlp_output_mean", out_mean_);
  w.record("mlp_output_scale", out_scale_);
  for (std::size_t l = 0; l < w_.size(); ++l) {
    w.record("mlp_weights", w_[l]);
    w.record("mlp_biases", b_[l]);
  }
}

Mlp Mlp::read(ModelReader& r) {
  Mlp m;
  const auto sizes = r.integers("mlp_layers", std::string_view::npos);
  if (sizes.size() < 2 || sizes.size() > 8) r.fail("mlp_layers: needs 2..8 layer sizes");
  for (const long long s : sizes) {
    if (s < 1 || s > kMaxWidth) r.fail("mlp_layers: a layer size out of 1..256");
    m.sizes_.push_back(static_cast<int>(s));
  }
  const auto n_in = static_cast<std::size_t>(sizes.front());
  const auto n_out = static_cast<std::size_t>(sizes.back());
  m.in_mean_ = r.numbers("mlp_input_mean", n_in);
  m.in_scale_ = r.numbers("mlp_input_scale", n_in);
  m.out_mean_ = r.numbers("mlp_output_mean", n_out);
  m.out_scale_ = r.numbers("mlp_output_scale", n_out);
  for (const double s : m.in_scale_) {
    if (!(s > 0.0)) r.fail("mlp_input_scale: a scale must be > 0");
  }
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const auto fan_in = static_cast<std::size_t>(sizes[l]);
    const auto fan_out = static_cast<std::size_t>(sizes[l + 1]);
    m.w_.push_back(r.numbers("mlp_weights", fan_in * fan_out));
    m.b_.push_back(r.numbers("mlp_biases", fan_out));
  }
  return m;
}

int stop_rule_count(StopRule rule, const std::vector<double>& h, double tolerance) {
  int count = 0;
  if (rule == StopRule::kChange) {
    for (std::size_t e = 1; e < h.size(); ++e) {
      count = std::abs(h[e] - h[e - 1]) < tolerance ? count + 1 : 0;  // NaN: not still
    }
    return count;
  }
  double best = h.empty() ? 0.0 : h[0];
  for (std::size_t e = 1; e < h.size(); ++e) {
    count = h[e] < best - tolerance ? 0 : count + 1;  // NaN: not an improvement
    if (h[e] < best) best = h[e];
  }
  return count;
}

bool stop_rule_fires(StopRule rule, const std::vector<double>& h, int patience,
                     double tolerance) {
  return stop_rule_count(rule, h, tolerance) >= patience;
}

const char* stop_rule_name(StopRule rule) {
  return rule == StopRule::kChange ? "change" : "no-improvement";
}

const std::map<std::string, StopRule>& stop_rules_by_name() {
  static const std::map<std::string, StopRule> rules = {
      {stop_rule_name(StopRule::kChange), StopRule::kChange},
      {stop_rule_name(StopRule::kNoImprovement), StopRule::kNoImprovement}};
  return rules;
}

Mlp train_mlp(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const MlpConfig& config,
              MlpTrainReport* report) {
  const auto n = static_cast<std::size_t>(x.rows());
  if (n == 0 || y.rows() != x.rows() || x.cols() < 1 || y.cols() < 1) {
    throw Error("MLP training: inputs and targets must be non-empty with the same rows");
  }
  if (x.cols() > kMaxWidth || y.cols() > kMaxWidth) throw Error("MLP training: too many columns");
  for (const int h : config.hidden) {
    if (h < 1 || h > kMaxWidth) throw Error("MLP training: hidden layer sizes must be 1..256");
  }
  if (!(config.learning_rate > 0.0) || config.patience < 1 || config.max_epochs < 1 ||
      config.batch_size < 0) {
    throw Error("MLP training: learning rate, patience and max epochs must be positive");
  }
  Mlp m;
  m.sizes_.push_back(static_cast<int>(x.cols()));
  m.sizes_.insert(m.sizes_.end(), config.hidden.begin(), config.hidden.end());
  m.sizes_.push_back(static_cast<int>(y.cols()));
  standardise(x, m.in_mean_, m.in_scale_);
  standardise(y, m.out_mean_, m.out_scale_);
  const std::size_t layers = m.sizes_.size() - 1;
  const auto n_in = static_cast<std::size_t>(x.cols());
  const auto n_out = static_cast<std::size_t>(y.cols());

  // Standardised data, one row per sample.
  std::vector<double> xs(n * n_in), ys(n * n_out);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n_in; ++j) {
      xs[i * n_in + j] =
          (x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) - m.in_mean_[j]) /
          m.in_scale_[j];
    }
    for (std::size_t j = 0; j < n_out; ++j) {
      ys[i * n_out + j] =
          (y(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) - m.out_mean_[j]) /
          m.out_scale_[j];
    }
  }

  // Glorot-uniform initialisation of weights and biases.
  std::mt19937_64 rng(config.seed);
  for (std::size_t l = 0; l < layers; ++l) {
    const auto fan_in = static_cast<std::size_t>(m.sizes_[l]);
    const auto fan_out = static_cast<std::size_t>(m.sizes_[l + 1]);
    const double bound = std::sqrt(6.0 / static_cast<double>(fan_in + fan_out));
    m.w_.emplace_back(fan_in * fan_out);
    m.b_.emplace_back(fan_out);
    for (double& v : m.w_[l]) v = (2.0 * uniform01(rng) - 1.0) * bound;
    for (double& v : m.b_[l]) v = (2.0 * uniform01(rng) - 1.0) * bound;
  }

  // Adam state and gradients, shaped like the parameters.
  auto zeros_like = [](const std::vector<std::vector<double>>& p) {
    std::vector<std::vector<double>> z;
    z.reserve(p.size());
    for (const auto& v : p) z.emplace_back(v.size(), 0.0);
    return z;
  };
  auto gw = zeros_like(m.w_), gb = zeros_like(m.b_);
  auto mw = zeros_like(m.w_), mb = zeros_like(m.b_);
  auto vw = zeros_like(m.w_), vb = zeros_like(m.b_);
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  double beta1_t = 1.0, beta2_t = 1.0;

  // Activations of every layer for one sample; deltas.
  std::vector<std::vector<double>> act(layers + 1);
  for (std::size_t l = 0; l <= layers; ++l) act[l].resize(static_cast<std::size_t>(m.sizes_[l]));
  std::vector<double> delta(kMaxWidth), delta_prev(kMaxWidth);

  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const std::size_t batch =
      config.batch_size == 0 ? n : std::min(n, static_cast<std::size_t>(config.batch_size));

  MlpTrainReport rep;
  for (int epoch = 1; epoch <= config.max_epochs; ++epoch) {
    for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
    double epoch_loss = 0.0;
    for (std::size_t start = 0; start < n; start += batch) {
      const std::size_t end = std::min(n, start + batch);
      for (auto& g : gw) std::fill(g.begin(), g.end(), 0.0);
      for (auto& g : gb) std::fill(g.begin(), g.end(), 0.0);
      for (std::size_t s = start; s < end; ++s) {
        const std::size_t i = order[s];
        std::copy(&xs[i * n_in], &xs[i * n_in] + n_in, act[0].begin());
        for (std::size_t l = 0; l < layers; ++l) {
          const auto fan_in = static_cast<std::size_t>(m.sizes_[l]);
          const auto fan_out = static_cast<std::size_t>(m.sizes_[l + 1]);
          const double* w = m.w_[l].data();
          const double* a = act[l].data();
          double* z = act[l + 1].data();
          std::copy(m.b_[l].begin(), m.b_[l].end(), z);
          for (std::size_t k = 0; k < fan_in; ++k) {
            for (std::size_t o = 0; o < fan_out; ++o) z[o] += w[k * fan_out + o] * a[k];
          }
          if (l + 1 < layers) {
            for (std::size_t o = 0; o < fan_out; ++o) z[o] = std::max(z[o], 0.0);
          }
        }
        // d(loss)/d(output) for loss = mean over outputs of squared error.
        for (std::size_t o = 0; o < n_out; ++o) {
          const double e = act[layers][o] - ys[i * n_out + o];
          epoch_loss += e * e / static_cast<double>(n_out);
          delta[o] = 2.0 * e / static_cast<double>(n_out);
        }
        for (std::size_t l = layers; l-- > 0;) {
          const auto fan_in = static_cast<std::size_t>(m.sizes_[l]);
          const auto fan_out = static_cast<std::size_t>(m.sizes_[l + 1]);
          const double* w = m.w_[l].data();
          double* g = gw[l].data();
          const double* d = delta.data();
          for (std::size_t o = 0; o < fan_out; ++o) gb[l][o] += d[o];
          for (std::size_t k = 0; k < fan_in; ++k) {
            const double a = act[l][k];
            for (std::size_t o = 0; o < fan_out; ++o) g[k * fan_out + o] += d[o] * a;
          }
          if (l == 0) break;
          for (std::size_t k = 0; k < fan_in; ++k) {
            double sum = 0.0;
            for (std::size_t o = 0; o < fan_out; ++o) sum += w[k * fan_out + o] * d[o];
            delta_prev[k] = act[l][k] > 0.0 ? sum : 0.0;
          }
          std::swap(delta, delta_prev);
        }
      }
      // One Adam step on the batch's mean gradient.
      const double scale = 1.0 / static_cast<double>(end - start);
      beta1_t *= kBeta1;
      beta2_t *= kBeta2;
      const double step = config.learning_rate * std::sqrt(1.0 - beta2_t) / (1.0 - beta1_t);
      const auto update = [&](std::vector<double>& p, const std::vector<double>& g,
                              std::vector<double>& mm, std::vector<double>& vv) {
        for (std::size_t k = 0; k < p.size(); ++k) {
          const double gk = g[k] * scale;
          mm[k] = kBeta1 * mm[k] + (1.0 - kBeta1) * gk;
          vv[k] = kBeta2 * vv[k] + (1.0 - kBeta2) * gk * gk;
          p[k] -= step * mm[k] / (std::sqrt(vv[k]) + kEps);
        }
      };
      for (std::size_t l = 0; l < layers; ++l) {
        update(m.w_[l], gw[l], mw[l], vw[l]);
        update(m.b_[l], gb[l], mb[l], vb[l]);
      }
    }
    epoch_loss /= static_cast<double>(n);
    rep.epochs = epoch;
    rep.mse = epoch_loss;
    rep.epoch_mse.push_back(epoch_loss);
    if (stop_rule_fires(config.stop_rule, rep.epoch_mse, config.patience, config.tolerance)) {
      rep.converged = true;
      break;
    }
  }
  if (report) *report = rep;
  return m;
}

}  // namespace teleop::learning
