// Par<SensAD> inside a ParameterSeedScope (core/common/parameter_seed.h): every seeded field
// gets its unit derivative and every other field zeros of the scope's length, whatever the
// number of seeded addresses (the open-addressing table holds up to 32; more are refused), for
// neighbouring fields (addresses 8 bytes apart, which hash to nearby slots), a field seeded twice
// (the first index wins) and nested scopes (the inner one wins).
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/parameter_seed.h"

namespace wedgeshift {
namespace {

// Checks Par on every field of `fields` with the first `seeded` of them seeded (in reverse
// order, so index k is field seeded − 1 − k) in vectors of `directions` entries.
void CheckScope(std::vector<double>& fields, int seeded, int offset, int directions) {
  std::vector<const double*> addresses;
  for (int k = 0; k < seeded; ++k) addresses.push_back(&fields[seeded - 1 - k]);
  std::vector<char> read(addresses.size(), 0);
  ParameterSeedScope scope(addresses, offset, directions, &read);
  for (int f = 0; f < static_cast<int>(fields.size()); ++f) {
    const SensAD p = Par<SensAD>(fields[f]);
    EXPECT_EQ(p.value(), fields[f]);
    ASSERT_EQ(p.derivatives().size(), directions) << "field " << f;
    for (int j = 0; j < directions; ++j) {
      const bool unit = f < seeded && j == offset + (seeded - 1 - f);
      EXPECT_EQ(p.derivatives()(j), unit ? 1.0 : 0.0) << "field " << f << ", direction " << j;
    }
  }
  for (int k = 0; k < seeded; ++k) EXPECT_EQ(read[k], 1) << "parameter " << k << " not marked read";
}

TEST(ParameterSeed, EverySeededFieldAndNoOtherGetsAUnitDerivative) {
  std::vector<double> fields(40);
  for (int i = 0; i < 40; ++i) fields[i] = 0.5 * i + 1.0;
  CheckScope(fields, 1, 0, 2);
  CheckScope(fields, 10, 0, 11);
  CheckScope(fields, 10, 1, 12);
  CheckScope(fields, kMaxSensDirections - 1, 0, kMaxSensDirections);  // a full table
}

TEST(ParameterSeed, MoreAddressesThanDirectionsCanHoldAreRefused) {
  std::vector<double> fields(60, 2.0);
  std::vector<const double*> addresses;
  for (int k = 0; k < 40; ++k) addresses.push_back(&fields[k]);
  EXPECT_THROW(ParameterSeedScope(addresses, 0, kMaxSensDirections), std::invalid_argument);
}

TEST(ParameterSeed, AFieldSeededTwiceTakesTheFirstIndexAndScopesNest) {
  std::vector<double> fields(4, 3.0);
  const std::vector<const double*> twice = {&fields[1], &fields[2], &fields[1]};
  ParameterSeedScope outer(twice, 0, 3);
  const SensAD p = Par<SensAD>(fields[1]);
  EXPECT_EQ(p.derivatives()(0), 1.0);
  EXPECT_EQ(p.derivatives()(2), 0.0);
  {
    const std::vector<const double*> inner_addresses = {&fields[3]};
    ParameterSeedScope inner(inner_addresses, 1, 2);
    EXPECT_EQ(Par<SensAD>(fields[3]).derivatives().size(), 2);
    EXPECT_EQ(Par<SensAD>(fields[3]).derivatives()(1), 1.0);
    EXPECT_EQ(Par<SensAD>(fields[1]).derivatives().sum(), 0.0);  // not seeded in the inner one
  }
  EXPECT_EQ(Par<SensAD>(fields[2]).derivatives()(1), 1.0);  // the outer one again
  EXPECT_EQ(Par<double>(fields[2]), 3.0);
}

}  // namespace
}  // namespace wedgeshift
