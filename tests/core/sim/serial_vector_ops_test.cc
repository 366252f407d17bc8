// The compiled serial N_Vector kernels (core/sim/serial_vector_ops.h) against the library's own
// nvector_serial operations: every operation CVODE can call, on random data, with the
// coefficient values nvector_serial.c special-cases (±1, a = ±b, 0) and the aliasings CVODE
// uses (z = x, z = y, X[0] = z, Y = Z). The results must be bit-identical, so a simulation gives
// the same numbers with either; and the grouped vector's norm is the largest of its parts'.
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "core/sim/serial_vector_ops.h"

namespace wedgeshift {
namespace {

constexpr int kN = 37;  // not a multiple of the vector width

class SerialOps : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override {
    for (N_Vector v : owned_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }
  // n vectors of random data (the same for the library's and the compiled set).
  std::vector<N_Vector> Make(bool compiled, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    std::vector<N_Vector> v;
    for (int i = 0; i < count; ++i) {
      N_Vector x = N_VNew_Serial(kN, ctx_);
      N_VEnableFusedOps_Serial(x, SUNTRUE);
      if (compiled) UseCompiledSerialOps(x);
      for (int j = 0; j < kN; ++j) NV_Ith_S(x, j) = u(rng) * std::pow(10.0, u(rng));
      NV_Ith_S(x, 3) = 0.0;  // a zero (InvTest, MinQuotient, ConstrMask)
      v.push_back(x);
      owned_.push_back(x);
    }
    return v;
  }
  // Runs op on the library's vectors and on the compiled ones; every vector must end equal
  // bit for bit, and so must the returned value.
  void Same(int count, const std::function<double(std::vector<N_Vector>&)>& op,
            const std::string& what) {
    std::vector<N_Vector> lib = Make(false, count, 7), ours = Make(true, count, 7);
    const double a = op(lib), b = op(ours);
    EXPECT_TRUE(std::memcmp(&a, &b, sizeof(double)) == 0 || (std::isnan(a) && std::isnan(b)))
        << what << ": returned " << a << " vs " << b;
    for (int i = 0; i < count; ++i)
      EXPECT_EQ(std::memcmp(NV_DATA_S(lib[i]), NV_DATA_S(ours[i]), sizeof(double) * kN), 0)
          << what << ": vector " << i << " differs";
  }
  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> owned_;
};

const std::vector<double> kCoefficients = {1.0, -1.0, 2.5, -2.5, 0.0, 0.3};

TEST_F(SerialOps, LinearSumInEverySpecialCaseAndAliasing) {
  for (double a : kCoefficients)
    for (double b : kCoefficients)
      for (int alias = 0; alias < 3; ++alias)
        Same(3, [&](std::vector<N_Vector>& v) {
          N_Vector z = alias == 0 ? v[2] : alias == 1 ? v[0] : v[1];
          N_VLinearSum(a, v[0], b, v[1], z);
          return 0.0;
        }, "LinearSum a=" + std::to_string(a) + " b=" + std::to_string(b) + " alias " +
               std::to_string(alias));
}

TEST_F(SerialOps, ElementwiseOperationsAndReductions) {
  for (double c : kCoefficients) {
    Same(2, [&](std::vector<N_Vector>& v) { N_VScale(c, v[0], v[1]); return 0.0; }, "Scale");
    Same(1, [&](std::vector<N_Vector>& v) { N_VScale(c, v[0], v[0]); return 0.0; }, "Scale in place");
    Same(1, [&](std::vector<N_Vector>& v) { N_VConst(c, v[0]); return 0.0; }, "Const");
    Same(2, [&](std::vector<N_Vector>& v) { N_VAddConst(v[0], c, v[1]); return 0.0; }, "AddConst");
    Same(2, [&](std::vector<N_Vector>& v) { N_VCompare(c, v[0], v[1]); return 0.0; }, "Compare");
  }
  Same(3, [](std::vector<N_Vector>& v) { N_VProd(v[0], v[1], v[2]); return 0.0; }, "Prod");
  Same(3, [](std::vector<N_Vector>& v) { N_VDiv(v[0], v[1], v[2]); return 0.0; }, "Div");
  Same(2, [](std::vector<N_Vector>& v) { N_VAbs(v[0], v[1]); return 0.0; }, "Abs");
  Same(2, [](std::vector<N_Vector>& v) { N_VInv(v[0], v[1]); return 0.0; }, "Inv");
  Same(2, [](std::vector<N_Vector>& v) { return double(N_VInvTest(v[0], v[1])); }, "InvTest");
  Same(3, [](std::vector<N_Vector>& v) { return double(N_VConstrMask(v[0], v[1], v[2])); },
       "ConstrMask");
  Same(2, [](std::vector<N_Vector>& v) { return N_VMinQuotient(v[0], v[1]); }, "MinQuotient");
  Same(2, [](std::vector<N_Vector>& v) { return N_VDotProd(v[0], v[1]); }, "DotProd");
  Same(1, [](std::vector<N_Vector>& v) { return N_VMaxNorm(v[0]); }, "MaxNorm");
  Same(1, [](std::vector<N_Vector>& v) { return N_VMin(v[0]); }, "Min");
  Same(1, [](std::vector<N_Vector>& v) { return N_VL1Norm(v[0]); }, "L1Norm");
  Same(2, [](std::vector<N_Vector>& v) { return N_VWrmsNorm(v[0], v[1]); }, "WrmsNorm");
  Same(2, [](std::vector<N_Vector>& v) { return N_VWL2Norm(v[0], v[1]); }, "WL2Norm");
  Same(3, [](std::vector<N_Vector>& v) { return N_VWrmsNormMask(v[0], v[1], v[2]); },
       "WrmsNormMask");
}

TEST_F(SerialOps, FusedOperations) {
  for (int nvec = 1; nvec <= 4; ++nvec)
    for (double c0 : {1.0, 0.7, -2.5}) {
      std::vector<double> c = {c0, -2.5, 2.5, 0.4};
      for (int alias = 0; alias < 2; ++alias)
        Same(nvec + 1, [&](std::vector<N_Vector>& v) {
          N_Vector z = alias ? v[0] : v[nvec];
          N_VLinearCombination(nvec, c.data(), v.data(), z);
          return 0.0;
        }, "LinearCombination nvec " + std::to_string(nvec) + " alias " + std::to_string(alias));
      for (int alias = 0; alias < 2; ++alias)
        Same(2 * nvec + 1, [&](std::vector<N_Vector>& v) {
          std::vector<N_Vector> Y(v.begin() + 1, v.begin() + 1 + nvec);
          std::vector<N_Vector> Z = alias ? Y : std::vector<N_Vector>(v.begin() + 1 + nvec, v.end());
          N_VScaleAddMulti(nvec, c.data(), v[0], Y.data(), alias ? Y.data() : Z.data());
          return 0.0;
        }, "ScaleAddMulti nvec " + std::to_string(nvec));
      Same(nvec + 1, [&](std::vector<N_Vector>& v) {
        std::vector<double> dots(nvec);
        N_VDotProdMulti(nvec, v[0], v.data() + 1, dots.data());
        double s = 0.0;
        for (double d : dots) s = s * 1.000001 + d;
        return s;
      }, "DotProdMulti");
    }
}

TEST_F(SerialOps, VectorArrayOperations) {
  const int nv = 3;
  for (double a : kCoefficients)
    for (double b : kCoefficients)
      Same(3 * nv, [&](std::vector<N_Vector>& v) {
        N_VLinearSumVectorArray(nv, a, v.data(), b, v.data() + nv, v.data() + 2 * nv);
        N_VLinearSumVectorArray(nv, a, v.data(), b, v.data() + nv, v.data() + nv);  // Z = Y
        return 0.0;
      }, "LinearSumVectorArray");
  std::vector<double> c = {1.0, -2.5, 0.3, 2.5};
  Same(2 * nv, [&](std::vector<N_Vector>& v) {
    N_VScaleVectorArray(nv, c.data(), v.data(), v.data() + nv);
    N_VScaleVectorArray(nv, c.data(), v.data(), v.data());
    N_VConstVectorArray(nv, 0.25, v.data() + nv);
    return 0.0;
  }, "Scale/ConstVectorArray");
  Same(2 * nv, [&](std::vector<N_Vector>& v) {
    std::vector<double> nrm(nv);
    N_VWrmsNormVectorArray(nv, v.data(), v.data() + nv, nrm.data());
    return nrm[0] + 3.0 * nrm[1] + 7.0 * nrm[2];
  }, "WrmsNormVectorArray");
  // CVODES' Nordsieck updates: nsum arrays of nvec vectors.
  for (int nsum = 1; nsum <= 4; ++nsum)
    for (double c0 : {1.0, 0.6}) {
      std::vector<double> cc = {c0, -2.5, 2.5, 0.4};
      Same((nsum + 1) * nv, [&](std::vector<N_Vector>& v) {
        std::vector<N_Vector*> X(nsum);
        for (int i = 0; i < nsum; ++i) X[i] = v.data() + i * nv;
        N_VLinearCombinationVectorArray(nv, nsum, cc.data(), X.data(), v.data() + nsum * nv);
        N_VLinearCombinationVectorArray(nv, nsum, cc.data(), X.data(), X[0]);  // X[0] = Z
        return 0.0;
      }, "LinearCombinationVectorArray nsum " + std::to_string(nsum));
      Same((2 * nsum + 1) * nv, [&](std::vector<N_Vector>& v) {
        std::vector<N_Vector*> Y(nsum), Z(nsum);
        for (int i = 0; i < nsum; ++i) {
          Y[i] = v.data() + (1 + i) * nv;
          Z[i] = v.data() + (1 + nsum + i) * nv;
        }
        N_VScaleAddMultiVectorArray(nv, nsum, cc.data(), v.data(), Y.data(), Z.data());
        N_VScaleAddMultiVectorArray(nv, nsum, cc.data(), v.data(), Y.data(), Y.data());
        return 0.0;
      }, "ScaleAddMultiVectorArray nsum " + std::to_string(nsum));
    }
}

// The grouped vector: 3 blocks of 5 entries, each in parts [0, 2) and [2, 5).
TEST_F(SerialOps, GroupedNormIsTheLargestPartNormAndClonesKeepIt) {
  for (int norm_groups : {3, 1}) {
    N_Vector x = NewGroupedSerialVector(3, 5, 2, norm_groups, ctx_);
    ASSERT_NE(x, nullptr);
    ASSERT_EQ(N_VGetLength(x), 15);
    N_Vector w = N_VClone(x);
    N_Vector e = N_VCloneEmpty(x);
    ASSERT_NE(w, nullptr);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(N_VGetArrayPointer(e), nullptr);
    for (int i = 0; i < 15; ++i) {
      NV_Ith_S(x, i) = 0.1 * (i + 1) * (i % 2 ? -1.0 : 1.0);
      NV_Ith_S(w, i) = 1.0 + 0.5 * i;
    }
    double worst = 0.0;
    for (int g = 0; g < norm_groups; ++g)
      for (auto [lo, hi] : {std::pair<int, int>{0, 2}, {2, 5}}) {
        double s = 0.0;
        for (int i = lo; i < hi; ++i) s += std::pow(NV_Ith_S(x, 5 * g + i) * NV_Ith_S(w, 5 * g + i), 2);
        worst = std::max(worst, std::sqrt(s / (hi - lo)));
      }
    EXPECT_NEAR(N_VWrmsNorm(x, w), worst, 1e-15 * worst) << "norm_groups " << norm_groups;
    // A clone of a clone keeps the layout and the compiled operations.
    N_Vector y = N_VClone(w);
    N_VScale(1.0, x, y);
    EXPECT_NEAR(N_VWrmsNorm(y, w), worst, 1e-15 * worst);
    N_VLinearSum(2.0, x, -1.0, x, y);
    for (int i = 0; i < 15; ++i) EXPECT_EQ(NV_Ith_S(y, i), NV_Ith_S(x, i));
    for (N_Vector v : {x, w, e, y}) N_VDestroy(v);
  }
}

}  // namespace
}  // namespace wedgeshift
