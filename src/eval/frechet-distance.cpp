#include "think2sing/eval/frechet-distance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

using Matrix = Eigen::MatrixXd;

// Symmetric PSD square root by eigendecomposition.
Matrix sqrt_psd(const Matrix& a) {
  Eigen::SelfAdjointEigenSolver<Matrix> eig(a);
  const Eigen::VectorXd root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * root.asDiagonal() * eig.eigenvectors().transpose();
}

double trace_sqrt_product(const Matrix& s1, const Matrix& s2) {
  const Matrix r1 = sqrt_psd(s1);
  Matrix m = r1 * s2 * r1;
  m = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
}

}  // namespace

GaussianMoments::GaussianMoments(std::size_t dim) : dim_(dim), shift_(dim, 0.0), sum_(dim, 0.0), outer_(dim * dim, 0.0) {}

void GaussianMoments::add(const double* x) {
  if (count_ == 0) shift_.assign(x, x + dim_);
  ++count_;
  thread_local std::vector<double> d;
  d.resize(dim_);
  for (std::size_t i = 0; i < dim_; ++i) {
    d[i] = x[i] - shift_[i];
    sum_[i] += d[i];
  }
  for (std::size_t i = 0; i < dim_; ++i) {
    if (d[i] == 0.0) continue;
    double* row = &outer_[i * dim_];
    for (std::size_t j = i; j < dim_; ++j) row[j] += d[i] * d[j];
  }
}

void GaussianMoments::merge(const GaussianMoments& o) {
  if (o.dim_ != dim_) throw InternalError("GaussianMoments::merge: dimensions differ");
  if (o.count_ == 0) return;
  if (count_ == 0) {
    *this = o;
    return;
  }
  // Re-express o's sums about this shift: x - s = (x - s_o) + (s_o - s).
  std::vector<double> delta(dim_);
  for (std::size_t i = 0; i < dim_; ++i) delta[i] = o.shift_[i] - shift_[i];
  const double n = static_cast<double>(o.count_);
  for (std::size_t i = 0; i < dim_; ++i)
    for (std::size_t j = i; j < dim_; ++j)
      outer_[i * dim_ + j] += o.outer_[i * dim_ + j] + delta[i] * o.sum_[j] + o.sum_[i] * delta[j] + n * delta[i] * delta[j];
  for (std::size_t i = 0; i < dim_; ++i) sum_[i] += o.sum_[i] + n * delta[i];
  count_ += o.count_;
}

std::vector<double> GaussianMoments::mean() const {
  std::vector<double> m(dim_, 0.0);
  if (count_ == 0) return m;
  for (std::size_t i = 0; i < dim_; ++i) m[i] = shift_[i] + sum_[i] / static_cast<double>(count_);
  return m;
}

std::vector<double> GaussianMoments::covariance() const {
  std::vector<double> c(dim_ * dim_, 0.0);
  if (count_ < 2) return c;
  const double n = static_cast<double>(count_);
  for (std::size_t i = 0; i < dim_; ++i)
    for (std::size_t j = i; j < dim_; ++j) {
      const double v = (outer_[i * dim_ + j] - sum_[i] * sum_[j] / n) / (n - 1.0);
      c[i * dim_ + j] = c[j * dim_ + i] = v;
    }
  return c;
}

double frechet_distance(const std::vector<double>& mu1, const std::vector<double>& sigma1, const std::vector<double>& mu2,
                        const std::vector<double>& sigma2, double eps) {
  const std::size_t d = mu1.size();
  if (mu2.size() != d || sigma1.size() != d * d || sigma2.size() != d * d) {
    throw InternalError("frechet_distance: mean and covariance sizes do not match");
  }
  const auto n = static_cast<Eigen::Index>(d);
  const Eigen::Map<const Eigen::VectorXd> m1(mu1.data(), n), m2(mu2.data(), n);
  Matrix s1 = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(sigma1.data(), n, n);
  Matrix s2 = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(sigma2.data(), n, n);
  s1 = 0.5 * (s1 + s1.transpose());
  s2 = 0.5 * (s2 + s2.transpose());
  const double mean_term = (m1 - m2).squaredNorm();
  double tr = trace_sqrt_product(s1, s2);
  if (!std::isfinite(tr)) {
    const Matrix offset = eps * Matrix::Identity(n, n);
    tr = trace_sqrt_product(s1 + offset, s2 + offset);
  }
  // Round-off can take a distance of identical Gaussians a hair below 0.
  return std::max(0.0, mean_term + s1.trace() + s2.trace() - 2.0 * tr);
}

double frechet_distance(const GaussianMoments& a, const GaussianMoments& b, double eps) {
  if (a.dim() != b.dim()) throw InternalError("frechet_distance: dimensions differ");
  return frechet_distance(a.mean(), a.covariance(), b.mean(), b.covariance(), eps);
}

}  // namespace t2s
