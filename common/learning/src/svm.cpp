#include "teleop/learning/svm.hpp"

#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>

namespace teleop::learning {
namespace detail {
void rbf_avx2(const double* sv_t, const double* sq, const double* x, std::size_t l, std::size_t d,
              double gamma, double* out);
}  // namespace detail
namespace {

const bool have_avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");

void quiet(const char*) {}

/// A dense sample as libsvm's sparse nodes: indices 1..d, then the -1 terminator.
void to_nodes(std::span<const double> x, svm_node* nodes) {
  for (std::size_t j = 0; j < x.size(); ++j) {
    nodes[j].index = static_cast<int>(j + 1);
    nodes[j].value = x[j];
  }
  nodes[x.size()].index = -1;
  nodes[x.size()].value = 0.0;
}

}  // namespace

double scale_gamma(const Eigen::MatrixXd& x) {
  const double n = static_cast<double>(x.size());
  double mean = 0.0;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) mean += x(r, c);
  }
  mean /= n;
  double var = 0.0;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) var += (x(r, c) - mean) * (x(r, c) - mean);
  }
  var /= n;
  return var > 0.0 ? 1.0 / (static_cast<double>(x.cols()) * var) : 1.0;
}

int SvmModel::predict(std::span<const double> x) const {
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
  // K(x, s) = exp(-γ |x - s|²) with |x - s|² = |s|² + |x|² - 2 s·x: one matrix-vector product
  // over every support vector, then one vectorised exp. Per thread scratch: no allocation
  // per sample once it has grown to the model's size.
  thread_local Eigen::VectorXd k;
  const Eigen::Index l = sv_rows_.rows();
  if (have_avx2) {
    k.resize((l + 3) & ~Eigen::Index{3});
    detail::rbf_avx2(sv_t_.data(), sv_sq_.data(), x.data(), static_cast<std::size_t>(l), x.size(),
                     gamma_, k.data());
  } else {
    k.resize(l);
    k.noalias() = sv_rows_ * xv;
    const double xx = xv.squaredNorm();
    k.head(l) = (gamma_ * (2.0 * k.array() - sv_sq_.array() - xx).min(0.0)).exp();
  }
  const std::size_t classes = labels_.size();
  int votes[16] = {};
  std::size_t p = 0;
  for (std::size_t i = 0; i < classes; ++i) {
    for (std::size_t j = i + 1; j < classes; ++j, ++p) {
      const Eigen::Index si = start_[i], sj = start_[j], ci = nsv_[i], cj = nsv_[j];
      const double sum = coef_rows_.row(static_cast<Eigen::Index>(j - 1))
                             .segment(si, ci)
                             .dot(k.segment(si, ci).transpose()) +
                         coef_rows_.row(static_cast<Eigen::Index>(i))
                             .segment(sj, cj)
                             .dot(k.segment(sj, cj).transpose()) -
                         rho_[p];
      ++votes[sum > 0.0 ? i : j];
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < classes; ++i) {
    if (votes[i] > votes[best]) best = i;
  }
  return labels_[best];
}

void SvmModel::check(const ModelReader* r) const {
  const auto fail = [&](const std::string& what) {
    if (r) r->fail(what);
    throw Error("SVM model: " + what);
  };
  const std::size_t k = labels_.size();
  if (k < 2 || k > 16) fail("needs 2..16 classes, has " + std::to_string(k));
  if (nsv_.size() != k) fail("support-vector counts do not match the classes");
  if (!(gamma_ > 0.0)) fail("gamma must be > 0");
  long long total = 0;
  for (const int n : nsv_) {
    if (n < 0) fail("a negative support-vector count");
    total += n;
  }
  if (total != sv_.cols()) fail("support-vector counts do not add up to the vectors given");
  if (rho_.size() != k * (k - 1) / 2) fail("needs k(k-1)/2 decision constants");
}

void SvmModel::prepare() {
  start_.assign(labels_.size(), 0);
  for (std::size_t i = 1; i < labels_.size(); ++i) start_[i] = start_[i - 1] + nsv_[i - 1];
  sv_rows_ = sv_.transpose();
  sv_t_ = sv_;  // row-major copy: feature j of every vector contiguous
  coef_rows_ = coef_;
  sv_sq_ = sv_.colwise().squaredNorm().transpose();
}

void SvmModel::write(ModelWriter& w) const {
  const long long dims[] = {static_cast<long long>(features()),
                            static_cast<long long>(labels_.size()),
                            static_cast<long long>(support_vectors())};
  w.record("svm_dims", dims);
  const double g[] = {gamma_};
  w.record("svm_gamma", g);
  std::vector<long long> l(labels_.begin(), labels_.end());
  w.record("svm_labels", l);
  std::vector<long long> n(nsv_.begin(), nsv_.end());
  w.record("svm_nsv", n);
  w.record("svm_rho", rho_);
  std::vector<double> row(static_cast<std::size_t>(coef_.rows() + sv_.rows()));
  for (Eigen::Index s = 0; s < sv_.cols(); ++s) {
    std::size_t i = 0;
    for (Eigen::Index c = 0; c < coef_.rows(); ++c) row[i++] = coef_(c, s);
    for (Eigen::Index f = 0; f < sv_.rows(); ++f) row[i++] = sv_(f, s);
    w.record("sv", row);
  }
}

SvmModel SvmModel::read(ModelReader& r) {
  SvmModel m;
  const auto dims = r.integers("svm_dims", 3);
  if (dims[0] < 1 || dims[0] > 1024 || dims[1] < 2 || dims[1] > 16 || dims[2] < 1 ||
      dims[2] > 1000000) {
    r.fail("svm_dims out of range (features 1..1024, classes 2..16, vectors 1..1e6)");
  }
  const auto d = static_cast<std::size_t>(dims[0]);
  const auto k = static_cast<std::size_t>(dims[1]);
  const auto l = static_cast<std::size_t>(dims[2]);
  m.gamma_ = r.numbers("svm_gamma", 1)[0];
  for (const long long v : r.integers("svm_labels", k)) m.labels_.push_back(static_cast<int>(v));
  for (const long long v : r.integers("svm_nsv", k)) {
    if (v < 0 || v > dims[2]) r.fail("svm_nsv: a count out of range");
    m.nsv_.push_back(static_cast<int>(v));
  }
  m.rho_ = r.numbers("svm_rho", k * (k - 1) / 2);
  // Read the vectors before sizing anything by svm_dims: a short file that claims 1e6
  // vectors of 1024 features must be refused, not first allocate 8 GB.
  std::vector<std::vector<double>> rows;
  for (std::size_t s = 0; s < l; ++s) rows.push_back(r.numbers("sv", k - 1 + d));
  m.sv_.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(l));
  m.coef_.resize(static_cast<Eigen::Index>(k - 1), static_cast<Eigen::Index>(l));
  for (std::size_t s = 0; s < l; ++s) {
    const std::vector<double>& row = rows[s];
    for (std::size_t c = 0; c + 1 < k; ++c)
      m.coef_(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(s)) = row[c];
    for (std::size_t f = 0; f < d; ++f)
      m.sv_(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(s)) = row[k - 1 + f];
  }
  m.check(&r);
  m.prepare();
  return m;
}

SvmModel train_svm(const Eigen::MatrixXd& x, std::span<const int> y, const SvmParams& params) {
  const auto n = static_cast<std::size_t>(x.rows());
  const auto d = static_cast<std::size_t>(x.cols());
  if (n == 0 || y.size() != n) throw Error("SVM training: labels do not match the samples");
  std::vector<svm_node> nodes(n * (d + 1));
  std::vector<svm_node*> rows(n);
  std::vector<double> labels(n);
  std::vector<double> sample(d);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < d; ++j)
      sample[j] = x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    rows[i] = &nodes[i * (d + 1)];
    to_nodes(sample, rows[i]);
    labels[i] = y[i];
  }
  svm_problem problem{static_cast<int>(n), labels.data(), rows.data()};
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = RBF;
  param.gamma = params.gamma > 0.0 ? params.gamma : scale_gamma(x);
  param.cache_size = 100;
  param.eps = 1e-3;
  param.C = params.c;
  param.shrinking = 1;
  param.probability = 0;
  if (const char* why = svm_check_parameter(&problem, &param)) {
    throw Error(std::string("SVM training: libsvm refuses the problem: ") + why);
  }
  svm_set_print_string_function(&quiet);
  svm_model* trained = svm_train(&problem, &param);
  const auto done = [](svm_model* p) { svm_free_and_destroy_model(&p); };
  const std::unique_ptr<svm_model, decltype(done)> owned(trained, done);

  SvmModel m;
  m.gamma_ = param.gamma;
  const auto k = static_cast<std::size_t>(trained->nr_class);
  const auto l = static_cast<Eigen::Index>(trained->l);
  m.labels_.assign(trained->label, trained->label + k);
  m.nsv_.assign(trained->nSV, trained->nSV + k);
  m.rho_.assign(trained->rho, trained->rho + k * (k - 1) / 2);
  m.sv_.setZero(static_cast<Eigen::Index>(d), l);
  m.coef_.resize(static_cast<Eigen::Index>(k - 1), l);
  for (Eigen::Index s = 0; s < l; ++s) {
    for (const svm_node* node = trained->SV[s]; node->index != -1; ++node) {
      m.sv_(node->index - 1, s) = node->value;
    }
    for (std::size_t c = 0; c + 1 < k; ++c)
      m.coef_(static_cast<Eigen::Index>(c), s) = trained->sv_coef[c][s];
  }
  m.check(nullptr);
  m.prepare();
  return m;
}

struct LibsvmPredictor::Impl {
  svm_model model{};
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
  std::vector<std::vector<double>> coef;
  std::vector<double*> coef_rows;
  std::vector<double> rho;
  std::vector<int> labels;
  std::vector<int> nsv;
  mutable std::vector<svm_node> query;
};

LibsvmPredictor::LibsvmPredictor(const SvmModel& m) : impl_(new Impl) {
  Impl& p = *impl_;
  const auto d = static_cast<std::size_t>(m.sv_.rows());
  const auto l = static_cast<std::size_t>(m.sv_.cols());
  const std::size_t k = m.labels_.size();
  p.nodes.resize(l * (d + 1));
  p.rows.resize(l);
  std::vector<double> sample(d);
  for (std::size_t s = 0; s < l; ++s) {
    for (std::size_t f = 0; f < d; ++f)
      sample[f] = m.sv_(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(s));
    p.rows[s] = &p.nodes[s * (d + 1)];
    to_nodes(sample, p.rows[s]);
  }
  p.coef.assign(k - 1, std::vector<double>(l));
  for (std::size_t c = 0; c + 1 < k; ++c) {
    for (std::size_t s = 0; s < l; ++s)
      p.coef[c][s] = m.coef_(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(s));
    p.coef_rows.push_back(p.coef[c].data());
  }
  p.rho = m.rho_;
  p.labels = m.labels_;
  p.nsv = m.nsv_;
  p.model.param.svm_type = C_SVC;
  p.model.param.kernel_type = RBF;
  p.model.param.gamma = m.gamma_;
  p.model.nr_class = static_cast<int>(k);
  p.model.l = static_cast<int>(l);
  p.model.SV = p.rows.data();
  p.model.sv_coef = p.coef_rows.data();
  p.model.rho = p.rho.data();
  p.model.label = p.labels.data();
  p.model.nSV = p.nsv.data();
  p.model.free_sv = 0;
  p.query.resize(d + 1);
}

LibsvmPredictor::~LibsvmPredictor() { delete impl_; }

int LibsvmPredictor::predict(std::span<const double> x) const {
  to_nodes(x, impl_->query.data());
  return static_cast<int>(svm_predict(&impl_->model, impl_->query.data()));
}

}  // namespace teleop::learning
