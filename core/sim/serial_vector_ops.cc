#include "core/sim/serial_vector_ops.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>

namespace wedgeshift {
namespace {

// The elementwise loops below carry WEDGESHIFT_VECTOR_CLONES (serial_vector_ops.h).

using Real = sunrealtype;
using Index = sunindextype;

inline Index Len(N_Vector v) { return NV_LENGTH_S(v); }
inline Real* Dat(N_Vector v) { return NV_DATA_S(v); }

// Elementwise z_i = op(x_i, y_i) where z may be x or y (CVODE updates in place: the Nordsieck
// prediction zn[j−1] += zn[j] runs q(q+1)/2 times a step). The three restrict-qualified loops
// let the compiler vectorise each case without its overlap test (which an exact alias fails).
template <class Op>
inline void Zip(Op op, const Real* __restrict x, const Real* __restrict y, Real* __restrict z,
                Index n) {
  for (Index i = 0; i < n; ++i) z[i] = op(x[i], y[i]);
}
template <class Op>
inline void ZipIntoX(Op op, Real* __restrict xz, const Real* __restrict y, Index n) {
  for (Index i = 0; i < n; ++i) xz[i] = op(xz[i], y[i]);
}
template <class Op>
inline void ZipIntoY(Op op, const Real* __restrict x, Real* __restrict yz, Index n) {
  for (Index i = 0; i < n; ++i) yz[i] = op(x[i], yz[i]);
}
template <class Op>
inline void ZipAny(Op op, const Real* x, const Real* y, Real* z, Index n) {
  if (z == x && z == y) {
    for (Index i = 0; i < n; ++i) z[i] = op(z[i], z[i]);
  } else if (z == x) {
    ZipIntoX(op, z, y, n);
  } else if (z == y) {
    ZipIntoY(op, x, z, n);
  } else {
    Zip(op, x, y, z, n);
  }
}

// z = a x + b y with nvector_serial.c's rounding: a = b (not ±1) is a (x + y) and a = −b (not
// ±1) is a (x − y); every other special case there (axpy, sum, difference, a = ±1) has the
// same value as a x + b y, and x + y when a = b = 1.
WEDGESHIFT_VECTOR_CLONES
void Lin(Real a, const Real* x, Real b, const Real* y, Real* z, Index n) {
  const bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
  if (!unit && a == b) {
    ZipAny([a](Real u, Real v) { return a * (u + v); }, x, y, z, n);
  } else if (!unit && a == -b) {
    ZipAny([a](Real u, Real v) { return a * (u - v); }, x, y, z, n);
  } else if (a == 1.0 && b == 1.0) {
    ZipAny([](Real u, Real v) { return u + v; }, x, y, z, n);
  } else {
    ZipAny([a, b](Real u, Real v) { return (a * u) + (b * v); }, x, y, z, n);
  }
}

void LinearSum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  Lin(a, Dat(x), b, Dat(y), Dat(z), Len(x));
}

WEDGESHIFT_VECTOR_CLONES
void Const(Real c, N_Vector z) {
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(z); i < n; ++i) zd[i] = c;
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const Real *xd = Dat(x), *yd = Dat(y);
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const Real *xd = Dat(x), *yd = Dat(y);
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

WEDGESHIFT_VECTOR_CLONES
void Scale(Real c, N_Vector x, N_Vector z) {
  ZipAny([c](Real u, Real) { return c * u; }, Dat(x), Dat(x), Dat(z), Len(x));
}

void Abs(N_Vector x, N_Vector z) {
  const Real* xd = Dat(x);
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const Real* xd = Dat(x);
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void AddConst(N_Vector x, Real b, N_Vector z) {
  const Real* xd = Dat(x);
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(x); i < n; ++i) zd[i] = xd[i] + b;
}

Real DotProd(N_Vector x, N_Vector y) {
  const Real *xd = Dat(x), *yd = Dat(y);
  Real sum = 0.0;
  for (Index i = 0, n = Len(x); i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

Real MaxNorm(N_Vector x) {
  const Real* xd = Dat(x);
  Real max = 0.0;
  for (Index i = 0, n = Len(x); i < n; ++i)
    if (std::abs(xd[i]) > max) max = std::abs(xd[i]);
  return max;
}

// Σ (x_i w_i)², summed in index order (the library's order, so the same rounding).
Real WSqrSum(const Real* xd, const Real* wd, Index n) {
  Real sum = 0.0;
  for (Index i = 0; i < n; ++i) {
    const Real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

Real WSqrSumLocal(N_Vector x, N_Vector w) { return WSqrSum(Dat(x), Dat(w), Len(x)); }

Real WSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id) {
  const Real *xd = Dat(x), *wd = Dat(w), *idd = Dat(id);
  Real sum = 0.0;
  for (Index i = 0, n = Len(x); i < n; ++i)
    if (idd[i] > 0.0) {
      const Real p = xd[i] * wd[i];
      sum += p * p;
    }
  return sum;
}

Real WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WSqrSum(Dat(x), Dat(w), Len(x)) / static_cast<Real>(Len(x)));
}

Real WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(WSqrSumMaskLocal(x, w, id) / static_cast<Real>(Len(x)));
}

Real Min(N_Vector x) {
  const Real* xd = Dat(x);
  Real min = xd[0];
  for (Index i = 1, n = Len(x); i < n; ++i)
    if (xd[i] < min) min = xd[i];
  return min;
}

Real WL2Norm(N_Vector x, N_Vector w) { return std::sqrt(WSqrSum(Dat(x), Dat(w), Len(x))); }

Real L1Norm(N_Vector x) {
  const Real* xd = Dat(x);
  Real sum = 0.0;
  for (Index i = 0, n = Len(x); i < n; ++i) sum += std::abs(xd[i]);
  return sum;
}

void Compare(Real c, N_Vector x, N_Vector z) {
  const Real* xd = Dat(x);
  Real* zd = Dat(z);
  for (Index i = 0, n = Len(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

booleantype InvTest(N_Vector x, N_Vector z) {
  const Real* xd = Dat(x);
  Real* zd = Dat(z);
  booleantype ok = SUNTRUE;
  for (Index i = 0, n = Len(x); i < n; ++i) {
    if (xd[i] == 0.0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  }
  return ok;
}

booleantype ConstrMask(N_Vector c, N_Vector x, N_Vector m) {
  const Real *cd = Dat(c), *xd = Dat(x);
  Real* md = Dat(m);
  bool violated = false;
  for (Index i = 0, n = Len(x); i < n; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    if ((std::abs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
        (std::abs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0)) {
      md[i] = 1.0;
      violated = true;
    }
  }
  return violated ? SUNFALSE : SUNTRUE;
}

Real MinQuotient(N_Vector num, N_Vector denom) {
  const Real *nd = Dat(num), *dd = Dat(denom);
  bool first = true;
  Real min = SUN_BIG_REAL;
  for (Index i = 0, n = Len(num); i < n; ++i) {
    if (dd[i] == 0.0) continue;
    const Real q = nd[i] / dd[i];
    if (first) {
      min = q;
      first = false;
    } else {
      min = min < q ? min : q;  // SUNMIN
    }
  }
  return min;
}

// z = Σ c_i X_i, accumulated vector by vector as the library does (same rounding per element).
WEDGESHIFT_VECTOR_CLONES
void Combine(int nvec, const Real* c, N_Vector* X, N_Vector z) {
  const Index n = Len(z);
  Real* zd = Dat(z);
  if (nvec == 1) {
    const Real* xd = Dat(X[0]);
    for (Index j = 0; j < n; ++j) zd[j] = c[0] * xd[j];
    return;
  }
  if (nvec == 2) {
    Lin(c[0], Dat(X[0]), c[1], Dat(X[1]), zd, n);
    return;
  }
  if (X[0] == z) {
    if (c[0] != 1.0) {
      const Real c0 = c[0];
      ZipAny([c0](Real u, Real) { return u * c0; }, zd, zd, zd, n);
    }
  } else {
    const Real c0 = c[0];
    ZipAny([c0](Real u, Real) { return c0 * u; }, Dat(X[0]), Dat(X[0]), zd, n);
  }
  for (int i = 1; i < nvec; ++i) {
    const Real ci = c[i];
    ZipAny([ci](Real zj, Real xj) { return zj + ci * xj; }, zd, Dat(X[i]), zd, n);
  }
}

int LinearCombination(int nvec, Real* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  Combine(nvec, c, X, z);
  return 0;
}

WEDGESHIFT_VECTOR_CLONES
int ScaleAddMulti(int nvec, Real* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const Index n = Len(x);
  const Real* xd = Dat(x);
  for (int i = 0; i < nvec; ++i) {
    const Real ai = a[i];
    ZipAny([ai](Real u, Real v) { return ai * u + v; }, xd, Dat(Y[i]), Dat(Z[i]), n);
  }
  return 0;
}

int DotProdMulti(int nvec, N_Vector x, N_Vector* Y, Real* dots) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) dots[i] = DotProd(x, Y[i]);
  return 0;
}

int LinearSumVectorArray(int nvec, Real a, N_Vector* X, Real b, N_Vector* Y,
                                N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) Lin(a, Dat(X[i]), b, Dat(Y[i]), Dat(Z[i]), Len(Z[0]));
  return 0;
}

int ScaleVectorArray(int nvec, Real* c, N_Vector* X, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) Scale(c[i], X[i], Z[i]);
  return 0;
}

int ConstVectorArray(int nvec, Real c, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) Const(c, Z[i]);
  return 0;
}

int WrmsNormVectorArray(int nvec, N_Vector* X, N_Vector* W, Real* nrm) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) nrm[i] = WrmsNorm(X[i], W[i]);
  return 0;
}

int WrmsNormMaskVectorArray(int nvec, N_Vector* X, N_Vector* W, N_Vector id, Real* nrm) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) nrm[i] = WrmsNormMask(X[i], W[i], id);
  return 0;
}

// Z[j][i] = a_j X_i + Y[j][i].
WEDGESHIFT_VECTOR_CLONES
int ScaleAddMultiVectorArray(int nvec, int nsum, Real* a, N_Vector* X, N_Vector** Y,
                                    N_Vector** Z) {
  if (nvec < 1 || nsum < 1) return -1;
  const Index n = Len(X[0]);
  for (int i = 0; i < nvec; ++i) {
    const Real* xd = Dat(X[i]);
    for (int j = 0; j < nsum; ++j) {
      const Real aj = a[j];
      ZipAny([aj](Real u, Real v) { return aj * u + v; }, xd, Dat(Y[j][i]), Dat(Z[j][i]), n);
    }
  }
  return 0;
}

// Z_j = Σ_i c_i X[i][j].
int LinearCombinationVectorArray(int nvec, int nsum, Real* c, N_Vector** X, N_Vector* Z) {
  if (nvec < 1 || nsum < 1) return -1;
  N_Vector column[64];
  if (nsum > 64) return -1;
  for (int j = 0; j < nvec; ++j) {
    for (int i = 0; i < nsum; ++i) column[i] = X[i][j];
    // X[0][j] == Z[j] exactly when the arrays alias (the library tests X[0] == Z).
    Combine(nsum, c, column, Z[j]);
  }
  return 0;
}

// The serial content (length, own_data, data: the fields nvector_serial.c reads) followed by
// the block layout. Allocated with malloc so N_VDestroy_Serial frees it.
struct GroupedContent {
  sunindextype length;
  booleantype own_data;
  Real* data;
  sunindextype group_size;
  sunindextype head;  // each block is two parts normed apart: [0, head) and [head, group_size)
  int norm_groups;
};
static_assert(offsetof(GroupedContent, data) ==
                  offsetof(_N_VectorContent_Serial, data),
              "GroupedContent must start with the serial content");

GroupedContent* Grouped(N_Vector v) { return static_cast<GroupedContent*>(v->content); }

// Σ (x_i w_i)² with four partial sums (a grouped vector is not the library's: its rounding
// need not match nvector_serial.c, and the four sums let the loop vectorise).
WEDGESHIFT_VECTOR_CLONES
Real WSqrSum4(const Real* __restrict xd, const Real* __restrict wd, Index n) {
  Real a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  Index i = 0;
  for (; i + 4 <= n; i += 4) {
    const Real p0 = xd[i] * wd[i], p1 = xd[i + 1] * wd[i + 1];
    const Real p2 = xd[i + 2] * wd[i + 2], p3 = xd[i + 3] * wd[i + 3];
    a0 += p0 * p0;
    a1 += p1 * p1;
    a2 += p2 * p2;
    a3 += p3 * p3;
  }
  for (; i < n; ++i) {
    const Real p = xd[i] * wd[i];
    a0 += p * p;
  }
  return (a0 + a1) + (a2 + a3);
}

Real GroupedWrmsNorm(N_Vector x, N_Vector w) {
  const GroupedContent* c = Grouped(x);
  const Real *xd = Dat(x), *wd = Dat(w);
  const sunindextype h = c->head, tail = c->group_size - c->head;
  Real worst = 0.0;  // the largest mean square
  for (int g = 0; g < c->norm_groups; ++g) {
    const Real* xg = xd + g * c->group_size;
    const Real* wg = wd + g * c->group_size;
    if (h > 0) worst = std::max(worst, WSqrSum4(xg, wg, h) / static_cast<Real>(h));
    if (tail > 0) worst = std::max(worst, WSqrSum4(xg + h, wg + h, tail) / static_cast<Real>(tail));
  }
  return std::sqrt(worst);
}

N_Vector CloneGrouped(N_Vector w, bool with_data) {
  // A new vector with w's operation table (not N_VCloneEmpty: that calls nvcloneempty, i.e.
  // this function).
  N_Vector v = N_VNewEmpty(w->sunctx);
  if (v == nullptr) return nullptr;
  if (N_VCopyOps(w, v) != 0) {
    N_VFreeEmpty(v);
    return nullptr;
  }
  auto* c = static_cast<GroupedContent*>(std::malloc(sizeof(GroupedContent)));
  if (c == nullptr) {
    N_VFreeEmpty(v);
    return nullptr;
  }
  *c = *Grouped(w);
  c->own_data = SUNFALSE;
  c->data = nullptr;
  if (with_data && c->length > 0) {
    c->data = static_cast<Real*>(std::malloc(sizeof(Real) * c->length));
    if (c->data == nullptr) {
      std::free(c);
      N_VFreeEmpty(v);
      return nullptr;
    }
    c->own_data = SUNTRUE;
  }
  v->content = c;
  return v;
}

N_Vector GroupedClone(N_Vector w) { return CloneGrouped(w, true); }
N_Vector GroupedCloneEmpty(N_Vector w) { return CloneGrouped(w, false); }

}  // namespace

N_Vector NewGroupedSerialVector(sunindextype groups, sunindextype group_size, sunindextype head,
                                int norm_groups, SUNContext ctx) {
  N_Vector proto = N_VNewEmpty_Serial(0, ctx);  // the serial operation table
  if (proto == nullptr) return nullptr;
  UseCompiledSerialOps(proto);
  proto->ops->nvwrmsnorm = GroupedWrmsNorm;
  proto->ops->nvclone = GroupedClone;
  proto->ops->nvcloneempty = GroupedCloneEmpty;
  // The prototype's own content becomes the grouped one (its serial content had no data).
  std::free(proto->content);
  auto* c = static_cast<GroupedContent*>(std::malloc(sizeof(GroupedContent)));
  if (c == nullptr) {
    proto->content = nullptr;
    N_VFreeEmpty(proto);
    return nullptr;
  }
  c->length = groups * group_size;
  c->own_data = SUNFALSE;
  c->data = nullptr;
  c->group_size = group_size;
  c->head = std::max<sunindextype>(0, std::min(head, group_size));
  c->norm_groups = std::max(1, std::min<int>(norm_groups, static_cast<int>(groups)));
  proto->content = c;
  N_Vector v = GroupedClone(proto);  // with its data
  N_VDestroy(proto);
  return v;
}

void UseCompiledSerialOps(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = LinearSum;
  o->nvconst = Const;
  o->nvprod = Prod;
  o->nvdiv = Div;
  o->nvscale = Scale;
  o->nvabs = Abs;
  o->nvinv = Inv;
  o->nvaddconst = AddConst;
  o->nvdotprod = DotProd;
  o->nvmaxnorm = MaxNorm;
  o->nvwrmsnorm = WrmsNorm;
  o->nvwrmsnormmask = WrmsNormMask;
  o->nvmin = Min;
  o->nvwl2norm = WL2Norm;
  o->nvl1norm = L1Norm;
  o->nvcompare = Compare;
  o->nvinvtest = InvTest;
  o->nvconstrmask = ConstrMask;
  o->nvminquotient = MinQuotient;
  // Local reductions (the MPI vectors' building blocks; a serial vector's are the whole ones).
  o->nvdotprodlocal = DotProd;
  o->nvmaxnormlocal = MaxNorm;
  o->nvminlocal = Min;
  o->nvl1normlocal = L1Norm;
  o->nvinvtestlocal = InvTest;
  o->nvconstrmasklocal = ConstrMask;
  o->nvminquotientlocal = MinQuotient;
  o->nvwsqrsumlocal = WSqrSumLocal;
  o->nvwsqrsummasklocal = WSqrSumMaskLocal;
  o->nvdotprodmultilocal = DotProdMulti;
  o->nvlinearcombination = LinearCombination;
  o->nvscaleaddmulti = ScaleAddMulti;
  o->nvdotprodmulti = DotProdMulti;
  o->nvlinearsumvectorarray = LinearSumVectorArray;
  o->nvscalevectorarray = ScaleVectorArray;
  o->nvconstvectorarray = ConstVectorArray;
  o->nvwrmsnormvectorarray = WrmsNormVectorArray;
  o->nvwrmsnormmaskvectorarray = WrmsNormMaskVectorArray;
  o->nvscaleaddmultivectorarray = ScaleAddMultiVectorArray;
  o->nvlinearcombinationvectorarray = LinearCombinationVectorArray;
}

}  // namespace wedgeshift
