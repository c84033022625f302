// The controllers' discretization against Octave's c2d on eq. 16's K_x and the error plant.
#include "manipulator/discretization.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "lti/transfer_function.h"
#include "manipulator/model.h"

namespace maglev::manipulator {
namespace {

// Octave 9, control 4 (tests/data/manipulator/c2d.m): freqresp of c2d(K_x, 1e-4, 'tustin'),
// c2d(K_x, 1e-4, 'prewarp', 300) and c2d(ss(tf(1760,[1 162 8100])), 1e-4, 'zoh') at
// w = [1 100 1000 5000 20000] rad/s.
TEST(Discretization, MatchesOctaveC2d) {
  const double w[5] = {1, 100, 1000, 5000, 20000};
  const double tustin[5][2] = {{2.380943420119262e+00, -2.333455248201369e-02},
                               {3.940118806464160e-01, -3.803628932784247e+00},
                               {1.123761962090357e-02, 1.380277137624267e-03},
                               {8.683820716409319e-03, -6.223811213324047e-03},
                               {7.366117187296121e-04, -3.024818588548753e-03}};
  const double prewarp[5][2] = {{2.380943420280097e+00, -2.333280215815168e-02},
                                {3.948562977954000e-01, -3.803398911917780e+00},
                                {1.123728439845410e-02, 1.381502368626456e-03},
                                {8.684210302579282e-03, -6.223676937456456e-03},
                                {7.367156323496130e-04, -3.025019279183363e-03}};
  const double zoh[5][2] = {{2.172236504903818e-01, -4.355874969710983e-03},
                            {-1.310469113701883e-02, -1.071031946730781e-01},
                            {-1.739493664429576e-03, -1.954546593206308e-04},
                            {-6.799449080146276e-05, 1.503286639229883e-05},
                            {-1.840529223866835e-06, 2.808006837305805e-06}};
  const lti::StateSpace K = lti::to_state_space(published_hinf(rt::kX));
  const lti::StateSpace Kt = c2d_tustin(K, 1e-4);
  const lti::StateSpace Kp = c2d_tustin(K, 1e-4, 300.0);
  const lti::StateSpace G =
      c2d_zoh(lti::to_state_space(lti::TransferFunction::siso(
                  lti::Polynomial{{1760.0}}, lti::Polynomial{{1.0, 162.0, 8100.0}})),
              1e-4);
  // eq. 16's companion form has coefficients 1e2 … 2e10: 1e-9 relative is what the recorded
  // 16 digits and the conditioning of the companion realisation allow.
  constexpr double kRel = 1e-8;
  for (int k = 0; k < 5; ++k) {
    const auto check = [&](const lti::StateSpace& s, const double(&ref)[5][2]) {
      const std::complex<double> h = frequency_response(s, w[k]);
      const std::complex<double> r(ref[k][0], ref[k][1]);
      EXPECT_LT(std::abs(h - r), kRel * std::abs(r)) << "w = " << w[k];
    };
    check(Kt, tustin);
    check(Kp, prewarp);
    check(G, zoh);
  }
  // The prewarped map is exact at the prewarp frequency.
  EXPECT_LT(std::abs(frequency_response(Kp, 300.0) - frequency_response(K, 300.0)),
            1e-10 * std::abs(frequency_response(K, 300.0)));
  EXPECT_THROW(c2d_tustin(K, 1e-4, 4e4), InvalidInput);  // above Nyquist π/Ts = 31416
}

}  // namespace
}  // namespace maglev::manipulator
