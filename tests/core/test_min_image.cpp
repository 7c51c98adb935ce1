// min_image and min_image_select (core/engine/min_image.h) against the formula they replace, bit
// for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/engine/min_image.h"

using namespace demcal;

namespace {

double reference(double d, double period) { return d - period * std::round(d / period); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(MinImage, EqualsDMinusPeriodTimesRoundBitForBit) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> period_of(1e-3, 50.0), q_of(-2.2, 2.2);
    for (int k = 0; k < 200000; ++k) {
        const double period = period_of(rng);
        const double d = q_of(rng) * period;
        ASSERT_TRUE(same_bits(min_image(d, period), reference(d, period))) << d << " " << period;
        ASSERT_TRUE(same_bits(min_image_select(d, period), reference(d, period))) << d << " " << period;
    }
}

TEST(MinImage, AgreesAtTheRoundingTiesAndSignedZero) {
    const double period = 0.7;
    for (double q : {0.5, -0.5, 1.5, -1.5, 1.0, -1.0, 2.5, -2.5}) {
        const double d = q * period;
        for (double e : {std::nextafter(d, -10.0), d, std::nextafter(d, 10.0)}) {
            EXPECT_TRUE(same_bits(min_image(e, period), reference(e, period))) << e;
            EXPECT_TRUE(same_bits(min_image_select(e, period), reference(e, period))) << e;
        }
    }
    EXPECT_TRUE(same_bits(min_image(-0.0, period), reference(-0.0, period)));
    EXPECT_TRUE(same_bits(min_image(0.0, period), reference(0.0, period)));
    EXPECT_TRUE(std::isnan(min_image(std::numeric_limits<double>::quiet_NaN(), period)));
    EXPECT_TRUE(same_bits(min_image(1e9, period), reference(1e9, period)));
    EXPECT_TRUE(same_bits(min_image_select(-0.0, period), reference(-0.0, period)));
    EXPECT_TRUE(same_bits(min_image_select(0.0, period), reference(0.0, period)));
    EXPECT_TRUE(std::isnan(min_image_select(std::numeric_limits<double>::quiet_NaN(), period)));
    EXPECT_TRUE(same_bits(min_image_select(1e9, period), reference(1e9, period)));
    EXPECT_TRUE(same_bits(min_image_select(-1e9, period), reference(-1e9, period)));
}

// Far images (min_image_select's own round): every tie q = m + 0.5 and its neighbours, both signs.
TEST(MinImage, TheSelectFormRoundsFarImagesAsRoundDoes) {
    for (double period : {0.7, 1.0, 3.0e-3}) {
        for (int m = 1; m < 40; ++m) {
            for (double sign : {1.0, -1.0}) {
                const double d = sign * (m + 0.5) * period;
                for (double e : {std::nextafter(d, -1e9), d, std::nextafter(d, 1e9), sign * m * period})
                    ASSERT_TRUE(same_bits(min_image_select(e, period), reference(e, period))) << e << " " << period;
            }
        }
    }
}
