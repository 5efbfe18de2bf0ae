// Reference integrals of the GGX microfacet model (FACTS.md, "Reference
// integrals for GGX"), computed by adaptive Gauss-Kronrod quadrature. Each
// tolerance is 10x the quadrature's own error estimate (floored at 10x the
// double rounding of the sum), so a wrong D, G1 or V fails and a right one
// passes whatever the quadrature needed.
#include <boost/math/quadrature/gauss_kronrod.hpp>

#include <cmath>
#include <cstdio>

#include "engine/render/brdf_reference.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::render {
namespace {

using boost::math::quadrature::gauss_kronrod;
constexpr double kPi = 3.14159265358979323846;

class GgxIntegralsTest : public heritage::testing::HeritageTest {};

double tolerance(double quadrature_error) { return std::max(10.0 * quadrature_error, 1e-13); }

// Integrates over theta in [0, pi/2] with the peak of narrow lobes resolved:
// the substitution theta = (pi/2) s^2 puts nodes densely near theta = 0.
template <typename F>
double integrate_theta(F f, double* error) {
  auto g = [&](double s) { return f(0.5 * kPi * s * s) * kPi * s; };
  return gauss_kronrod<double, 61>::integrate(g, 0.0, 1.0, 15, 1e-13, error);
}

TEST_F(GgxIntegralsTest, ProjectedAreaOfMicrofacetsIsOne) {
  for (double alpha : {0.05, 0.3, 1.0}) {
    double err = 0.0;
    // int D(m) (n.m) dw over the hemisphere; D depends on theta only.
    const double integral = integrate_theta(
        [&](double theta) {
          return 2.0 * kPi * brdf::ggx_distribution_cos(alpha, std::cos(theta)) * std::cos(theta) * std::sin(theta);
        },
        &err);
    EXPECT_NEAR(integral, 1.0, tolerance(err)) << "alpha " << alpha << ", quadrature error " << err;
  }
}

TEST_F(GgxIntegralsTest, WeakWhiteFurnaceIsOne) {
  // int D(m) G1(v) max(0, v.m) / (n.v) dw_m = 1 for every view direction.
  for (double alpha : {0.05, 0.3, 1.0}) {
    for (double theta_v : {0.0, 0.5, 1.0, 1.4}) {
      const double nv = std::cos(theta_v);
      const double vx = std::sin(theta_v);
      const double g1 = brdf::smith_ggx_g1(alpha, nv);
      double outer_err = 0.0;
      const double integral = integrate_theta(
          [&](double theta) {
            const double st = std::sin(theta), ct = std::cos(theta);
            // The azimuthal integral of max(0, a cos(phi) + b) in closed form.
            const double a = vx * st, b = nv * ct;
            double over_phi = 0.0;
            if (b >= a) {
              over_phi = 2.0 * kPi * b;
            } else if (b > -a) {
              const double phi0 = std::acos(-b / a);
              over_phi = 2.0 * (a * std::sin(phi0) + b * phi0);
            }
            return brdf::ggx_distribution_cos(alpha, ct) * g1 * over_phi / nv * st;
          },
          &outer_err);
      EXPECT_NEAR(integral, 1.0, tolerance(outer_err)) << "alpha " << alpha << ", theta_v " << theta_v;
    }
  }
}

TEST_F(GgxIntegralsTest, AlbedoAtNormalViewWithUnitFresnelAndShadowing) {
  // E(1) = int D G F / (4 (n.l)(n.v)) (n.l) dw_l with F = G = 1 and v = n
  // equals 1 / (1 + alpha^2): h is halfway between l and n, so n.h = cos(theta_l / 2).
  for (double alpha : {0.05, 0.3, 1.0}) {
    double err = 0.0;
    const double integral = integrate_theta(
        [&](double theta_l) {
          const double n_dot_h = std::cos(0.5 * theta_l);
          return 2.0 * kPi * brdf::ggx_distribution_cos(alpha, n_dot_h) / 4.0 * std::sin(theta_l);
        },
        &err);
    EXPECT_NEAR(integral, 1.0 / (1.0 + alpha * alpha), tolerance(err)) << "alpha " << alpha;
  }
}

TEST_F(GgxIntegralsTest, MirrorDistributionEqualsTextbookForm) {
  // The fp32 |n x h|^2 form used by the shader against the double textbook
  // form; the worst relative difference is printed and asserted at about 10x.
  double worst = 0.0;
  for (float alpha : {0.045f * 0.045f, 0.05f, 0.3f, 1.0f}) {
    for (int i = 0; i <= 1000; ++i) {
      const float theta = 1.5707963f * static_cast<float>(i) / 1000.0f;
      const glm::vec3 n(0.0f, 0.0f, 1.0f);
      const glm::vec3 h(std::sin(theta), 0.0f, std::cos(theta));
      const float d = brdf::ggx_distribution(alpha, std::max(0.0f, h.z), n, h);
      // The double reference from the angle itself: 1 - cos^2 from a rounded
      // cosine would be the very cancellation the shader's form avoids.
      const double th = static_cast<double>(theta), a2 = static_cast<double>(alpha) * alpha;
      const double den = std::sin(th) * std::sin(th) + a2 * std::cos(th) * std::cos(th);
      const double ref = a2 / (kPi * den * den);
      worst = std::max(worst, std::abs(d - ref) / ref);
    }
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_relative", text);
  EXPECT_LT(worst, 5e-6);
}

}  // namespace
}  // namespace heritage::render
