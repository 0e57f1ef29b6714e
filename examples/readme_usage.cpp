// The README's usage example: correlation of a GSoG template with a SoG observation and its gradient.
#include <gkc/core.hpp>
#include <iostream>

int main() {
  gkc::AnisotropicSet3d body;  // template: anisotropic kernels (metres)
  body.push_back(gkc::Anisotropic3d({0, 0, 1.0}, Eigen::Vector3d(0.02, 0.01, 0.06).asDiagonal()));
  gkc::IsotropicSet3d cloud;  // observation: isotropic kernels, σ² in m²
  cloud.push_back(gkc::Isotropic3d({0.01, 0, 1.02}, 0.0004));
  cloud.push_back(gkc::Isotropic3d({-0.02, 0.01, 0.95}, 0.0004));
  gkc::CorrelationWorkspace<double, 3> ws;  // reuse across calls: no allocation after the first
  gkc::MeansMatrix<double, 3> grad;         // ∂KC/∂μ_i, one column per template kernel
  const double kc = gkc::correlation(body, cloud, ws, {}, &grad);  // eq. 5.7
  std::cout << "KC = " << kc << ", dKC/dmu_0 = " << grad.col(0).transpose() << "\n";
  return kc > 0 ? 0 : 1;
}
