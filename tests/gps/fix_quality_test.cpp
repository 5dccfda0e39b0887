#include "nav/gps/fix_quality.hpp"

#include <gtest/gtest.h>

#include "nav/core/plausibility.hpp"

namespace nav::gps {

TEST(FixQuality, GivenAccuracyOrHdopWhenMappedThenSigmaFollowsThePreferenceOrder) {
  FixQualityConfig cfg;
  GpsFix f;
  f.lat_deg = 37.0;
  f.lon_deg = -122.0;
  EXPECT_DOUBLE_EQ(horizontalSigmaM(f, cfg), cfg.default_sigma_m);
  f.hdop = 2.0;
  EXPECT_DOUBLE_EQ(horizontalSigmaM(f, cfg), 2.0 * cfg.uere_m);
  f.acc_m = 3.0;
  EXPECT_DOUBLE_EQ(horizontalSigmaM(f, cfg), 3.0);
  f.acc_m = 0.2;
  EXPECT_DOUBLE_EQ(horizontalSigmaM(f, cfg), cfg.min_sigma_m);
}

TEST(FixPlausibility, GivenImpossibleFixesWhenCheckedThenEachIsNamed) {
  GpsFix f;
  f.lat_deg = 37.0;
  f.lon_deg = -122.0;
  EXPECT_EQ(checkGpsFix(f), SampleCheck::kOk);
  f.lat_deg = 91.0;
  EXPECT_EQ(checkGpsFix(f), SampleCheck::kOutOfRange);
  f.lat_deg = 0.0;
  f.lon_deg = 0.0;
  EXPECT_EQ(checkGpsFix(f), SampleCheck::kNullIsland);
  f.lat_deg = 1.0;
  f.hdop = 0.0;
  EXPECT_EQ(checkGpsFix(f), SampleCheck::kBadQuality);
  f.hdop = kNaN;
  f.lon_deg = kNaN;
  EXPECT_EQ(checkGpsFix(f), SampleCheck::kNotFinite);
}

}  // namespace nav::gps
