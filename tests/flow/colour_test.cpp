// Tests of flow/colour: the colour maps, the scalar of a bubble and the one range rule.
#include "flow/colour.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/exceptions.h"

namespace bubbles::flow {
namespace {

TEST(ColourMap, EndpointsClampingAndNames) {
  EXPECT_TRUE(colour_map(0.0, "grey").isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(colour_map(0.25, "grey").isApprox(Vec3(0.25, 0.25, 0.25)));
  EXPECT_TRUE(colour_map(2.0, "grey").isApprox(Vec3(1, 1, 1)));
  EXPECT_TRUE(colour_map(-1.0).isApprox(colour_map(0.0)));
  EXPECT_NEAR(colour_map(0.0).x(), 0.267, 1e-3);              // viridis: dark purple ...
  EXPECT_NEAR(colour_map(1.0).y(), 0.906, 1e-3);              // ... to yellow
  EXPECT_NEAR(colour_map(0.5, "coolwarm").x(), 0.865, 1e-3);  // grey middle
  EXPECT_GT(colour_map(0.0, "coolwarm").z(), 0.7);            // blue
  EXPECT_GT(colour_map(1.0, "coolwarm").x(), 0.7);            // red
  EXPECT_THROW(colour_map(0.5, "jet"), InvalidInput);
  EXPECT_THROW(colour_map(std::nan(""), "grey"), InvalidInput);
}

TEST(ColourMap, ViridisTableAgreesWithAPolynomialFit) {
  // An independent 6th-order polynomial fit of viridis (a few hundredths from the true map).
  const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                          {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                          {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                          {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                          {6.228269936347081, 14.17993336680509, 56.69055260068105},
                          {4.776384997670288, -13.74514537774601, -65.35303263337234},
                          {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  for (int i = 0; i <= 32; ++i) {
    const double t = i / 32.0;
    const Vec3 v = colour_map(t);
    for (int k = 0; k < 3; ++k) {
      double p = 0;
      for (int j = 6; j >= 0; --j) p = p * t + c[j][k];
      EXPECT_NEAR(v[k], p, 0.03) << "t = " << t << " channel " << k;
    }
  }
}

TEST(ColourMap, RejectsUnknownNamesAndNaN) {
  EXPECT_THROW(colour_map(0.5, "jet"), InvalidInput);
  EXPECT_THROW(colour_map(NAN), InvalidInput);
  EXPECT_TRUE(colour_of(NAN, {0, 1}, "viridis").isApprox(Vec3::Constant(0.5)));  // no data
  EXPECT_TRUE(colour_of(3.0, {2, 4}, "grey").isApprox(Vec3::Constant(0.5)));
}

TEST(ColourScalars, NamesRoundTripAndValues) {
  for (const ColourScalar s :
       {ColourScalar::volume, ColourScalar::relative_volume, ColourScalar::speed}) {
    EXPECT_EQ(parse_colour_scalar(to_string(s)), s);
  }
  EXPECT_EQ(parse_colour_scalar("relative-volume"), ColourScalar::relative_volume);
  EXPECT_THROW(parse_colour_scalar("pressure"), InvalidInput);
  EXPECT_EQ(scalar_value(ColourScalar::volume, 2, 4, 7), 2);
  EXPECT_EQ(scalar_value(ColourScalar::relative_volume, 2, 4, 7), 0.5);
  EXPECT_EQ(scalar_value(ColourScalar::speed, 2, 4, 7), 7);
}

TEST(ColourRange, RequestedEndsWinObservedFillTheRestEmptyRangesWiden) {
  const ColourRange given = colour_range(0.2, 0.8, -5, 5, ColourScalar::speed);
  EXPECT_EQ(given.min, 0.2);
  EXPECT_EQ(given.max, 0.8);
  const ColourRange data = colour_range(NAN, NAN, 1, 3, ColourScalar::volume);
  EXPECT_EQ(data.min, 1);
  EXPECT_EQ(data.max, 3);
  const ColourRange half = colour_range(NAN, 10, 1, 3, ColourScalar::volume);
  EXPECT_EQ(half.min, 1);
  EXPECT_EQ(half.max, 10);
  // One value: widened by 5% of it each way.
  const ColourRange one = colour_range(NAN, NAN, 2, 2, ColourScalar::volume);
  EXPECT_DOUBLE_EQ(one.min, 1.9);
  EXPECT_DOUBLE_EQ(one.max, 2.1);
  // Nothing observed: relative volume centres on 1, the others on 0 (then widened by 1e-9).
  const ColourRange none =
      colour_range(NAN, NAN, INFINITY, -INFINITY, ColourScalar::relative_volume);
  EXPECT_DOUBLE_EQ(0.5 * (none.min + none.max), 1.0);
  EXPECT_GT(none.max, none.min);
  const ColourRange zero = colour_range(NAN, NAN, INFINITY, -INFINITY, ColourScalar::speed);
  EXPECT_NEAR(zero.min, -1e-9, 1e-18);
  EXPECT_NEAR(zero.max, 1e-9, 1e-18);
}

}  // namespace
}  // namespace bubbles::flow
