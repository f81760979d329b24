#pragma once
// The Fréchet distance between two Gaussians (the "FID" formula without the Inception network):
//
//   d^2 = || mu_1 - mu_2 ||^2 + Tr( S_1 + S_2 - 2 (S_1 S_2)^{1/2} )
//
// with Tr (S_1 S_2)^{1/2} = Tr ( S_1^{1/2} S_2 S_1^{1/2} )^{1/2}, evaluated by two symmetric
// eigendecompositions (Eigen::SelfAdjointEigenSolver; negative round-off eigenvalues clamped to 0).
// When the result is not finite, eps is added to both diagonals and it is computed again, as
// Bailando's and MMHead's calculate_frechet_distance do around scipy.linalg.sqrtm. The result is
// the squared distance (as FID is), in the squared units of the features.
//
// Thread-safety: pure functions; a GaussianMoments is not shared between threads while adding.
#include <cstddef>
#include <vector>

namespace t2s {

// Running mean and covariance of dim-dimensional samples (double sums, shifted by the first
// sample for accuracy). Covariance is unbiased (N - 1), as numpy's np.cov.
class GaussianMoments {
 public:
  explicit GaussianMoments(std::size_t dim);
  std::size_t dim() const { return dim_; }
  std::size_t count() const { return count_; }
  void add(const double* sample);
  void merge(const GaussianMoments& other);  // same dim; pools the samples
  std::vector<double> mean() const;          // [dim]
  std::vector<double> covariance() const;    // [dim * dim], row-major; zeros for fewer than 2 samples

 private:
  std::size_t dim_;
  std::size_t count_ = 0;
  std::vector<double> shift_;  // the first sample
  std::vector<double> sum_;    // of (x - shift)
  std::vector<double> outer_;  // of (x - shift)(x - shift)^T, upper triangle kept
};

// d^2 above; mu [dim], sigma [dim * dim] row-major (symmetrised before use).
// Throws InternalError on mismatched sizes.
double frechet_distance(const std::vector<double>& mu1, const std::vector<double>& sigma1, const std::vector<double>& mu2,
                        const std::vector<double>& sigma2, double eps = 1e-6);
double frechet_distance(const GaussianMoments& a, const GaussianMoments& b, double eps = 1e-6);

}  // namespace t2s
