#include "adaptation/simd_kernels.h"

#include <stdexcept>
#include <string>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define EBBA_SIMD_X86 1
#endif

namespace ebba::adaptation {

namespace {

// sum_j k_j (a_jj k_j + 2 sum_{i<j} a_ij k_i), column by column.
double portable(const Eigen::Ref<const Eigen::MatrixXd>& a,
                const Eigen::Ref<const Eigen::VectorXd>& k) {
  double q = 0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    q += k(j) * (a(j, j) * k(j) + 2.0 * a.col(j).head(j).dot(k.head(j)));
  return q;
}

#ifdef EBBA_SIMD_X86
// The same sum with four lanes per multiply-add. Only intrinsics and lambdas inside the AVX2
// functions: an inline function of a header compiled here with AVX2 could be the copy the
// linker keeps for every other caller, on any CPU.
// The sum of the four lanes of s.
__attribute__((target("avx2,fma"))) double hsum(__m256d s) {
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(s), _mm256_extractf128_pd(s, 1));
  return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
}

__attribute__((target("avx2,fma"))) double avx2Fma(const double* a, long lda, const double* k,
                                                   long n) {
  double q = 0;
  for (long j = 0; j < n; ++j) {
    const double* col = a + j * lda;
    // Four accumulators: a multiply-add's latency is four of its issue slots.
    __m256d s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd(), s2 = _mm256_setzero_pd(),
            s3 = _mm256_setzero_pd();
    long i = 0;
    for (; i + 16 <= j; i += 16) {
      s0 = _mm256_fmadd_pd(_mm256_loadu_pd(col + i), _mm256_loadu_pd(k + i), s0);
      s1 = _mm256_fmadd_pd(_mm256_loadu_pd(col + i + 4), _mm256_loadu_pd(k + i + 4), s1);
      s2 = _mm256_fmadd_pd(_mm256_loadu_pd(col + i + 8), _mm256_loadu_pd(k + i + 8), s2);
      s3 = _mm256_fmadd_pd(_mm256_loadu_pd(col + i + 12), _mm256_loadu_pd(k + i + 12), s3);
    }
    for (; i + 4 <= j; i += 4)
      s0 = _mm256_fmadd_pd(_mm256_loadu_pd(col + i), _mm256_loadu_pd(k + i), s0);
    double dot = hsum(_mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3)));
    for (; i < j; ++i) dot += col[i] * k[i];
    q += k[j] * (col[j] * k[j] + 2.0 * dot);
  }
  return q;
}

// The four lanes' sums of a, b, c and d, in that order.
__attribute__((target("avx2,fma"))) __m256d sum4(__m256d a, __m256d b, __m256d c, __m256d d) {
  const __m256d ab = _mm256_hadd_pd(a, b);  // a0+a1 b0+b1 a2+a3 b2+b3
  const __m256d cd = _mm256_hadd_pd(c, d);
  const __m256d lo = _mm256_permute2f128_pd(ab, cd, 0x20);  // a0+a1 b0+b1 c0+c1 d0+d1
  const __m256d hi = _mm256_permute2f128_pd(ab, cd, 0x31);  // a2+a3 b2+b3 c2+c3 d2+d3
  return _mm256_add_pd(lo, hi);
}

// avx2Fma for four vectors k0..k3 (columns of ldk) at once: each chunk of A loaded once, eight
// accumulators (two chunks of the four vectors) to cover the multiply-add's latency.
__attribute__((target("avx2,fma"))) void avx2Fma4(const double* a, long lda, const double* k,
                                                  long ldk, long n, double* out) {
  const double* k0 = k;
  const double* k1 = k + ldk;
  const double* k2 = k + 2 * ldk;
  const double* k3 = k + 3 * ldk;
  __m256d q = _mm256_setzero_pd();
  for (long j = 0; j < n; ++j) {
    const double* col = a + j * lda;
    __m256d s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd(), s2 = _mm256_setzero_pd(),
            s3 = _mm256_setzero_pd(), t0 = _mm256_setzero_pd(), t1 = _mm256_setzero_pd(),
            t2 = _mm256_setzero_pd(), t3 = _mm256_setzero_pd();
    long i = 0;
    for (; i + 8 <= j; i += 8) {
      const __m256d x = _mm256_loadu_pd(col + i), y = _mm256_loadu_pd(col + i + 4);
      s0 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k0 + i), s0);
      s1 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k1 + i), s1);
      s2 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k2 + i), s2);
      s3 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k3 + i), s3);
      t0 = _mm256_fmadd_pd(y, _mm256_loadu_pd(k0 + i + 4), t0);
      t1 = _mm256_fmadd_pd(y, _mm256_loadu_pd(k1 + i + 4), t1);
      t2 = _mm256_fmadd_pd(y, _mm256_loadu_pd(k2 + i + 4), t2);
      t3 = _mm256_fmadd_pd(y, _mm256_loadu_pd(k3 + i + 4), t3);
    }
    if (i + 4 <= j) {
      const __m256d x = _mm256_loadu_pd(col + i);
      s0 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k0 + i), s0);
      s1 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k1 + i), s1);
      s2 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k2 + i), s2);
      s3 = _mm256_fmadd_pd(x, _mm256_loadu_pd(k3 + i), s3);
      i += 4;
    }
    double r0 = 0, r1 = 0, r2 = 0, r3 = 0;
    for (; i < j; ++i) {
      r0 += col[i] * k0[i];
      r1 += col[i] * k1[i];
      r2 += col[i] * k2[i];
      r3 += col[i] * k3[i];
    }
    const __m256d dot = _mm256_add_pd(sum4(_mm256_add_pd(s0, t0), _mm256_add_pd(s1, t1),
                                           _mm256_add_pd(s2, t2), _mm256_add_pd(s3, t3)),
                                      _mm256_setr_pd(r0, r1, r2, r3));
    const __m256d kj = _mm256_setr_pd(k0[j], k1[j], k2[j], k3[j]);
    // q += k_j (a_jj k_j + 2 dot)
    const __m256d inner = _mm256_fmadd_pd(_mm256_set1_pd(col[j]), kj, _mm256_add_pd(dot, dot));
    q = _mm256_fmadd_pd(kj, inner, q);
  }
  _mm256_storeu_pd(out, q);
}

// Per column: the differences four rows at a time, the tail rows one by one; four columns'
// sums reduced together.
__attribute__((target("avx2,fma"))) void distancesAvx2Fma(const double* xs, long ld, long dim,
                                                          long n, const double* x, double* out) {
  const long full = dim / 4 * 4;
  auto column = [&](const double* c) __attribute__((target("avx2,fma"))) {
    __m256d s = _mm256_setzero_pd();
    for (long r = 0; r < full; r += 4) {
      const __m256d d = _mm256_sub_pd(_mm256_loadu_pd(c + r), _mm256_loadu_pd(x + r));
      s = _mm256_fmadd_pd(d, d, s);
    }
    return s;
  };
  auto tail = [&](const double* c) {
    double t = 0;
    for (long r = full; r < dim; ++r) t += (c[r] - x[r]) * (c[r] - x[r]);
    return t;
  };
  long i = 0;
  for (; i + 4 <= n; i += 4) {
    const double* c = xs + i * ld;
    const __m256d s = sum4(column(c), column(c + ld), column(c + 2 * ld), column(c + 3 * ld));
    const __m256d t = _mm256_setr_pd(tail(c), tail(c + ld), tail(c + 2 * ld), tail(c + 3 * ld));
    _mm256_storeu_pd(out + i, _mm256_add_pd(s, t));
  }
  for (; i < n; ++i) {
    const double* c = xs + i * ld;
    out[i] = hsum(column(c)) + tail(c);
  }
}

// exp(x) of four lanes, x in [-708, 0] (clamped there by the caller): x = n ln2 + r, exp(r)
// = 1 + 2 r P(r^2) / (Q(r^2) - r P(r^2)) (Cephes' coefficients, as Eigen's pexp), times 2^n.
__attribute__((target("avx2,fma"))) __m256d exp4(__m256d x) {
  const __m256d log2e = _mm256_set1_pd(1.4426950408889634073599);
  const __m256d c1 = _mm256_set1_pd(0.693145751953125);
  const __m256d c2 = _mm256_set1_pd(1.42860682030941723212e-6);
  const __m256d fx =
      _mm256_round_pd(_mm256_mul_pd(x, log2e), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256d r = _mm256_fnmadd_pd(fx, c1, x);
  r = _mm256_fnmadd_pd(fx, c2, r);
  const __m256d r2 = _mm256_mul_pd(r, r);
  __m256d px = _mm256_fmadd_pd(_mm256_set1_pd(1.26177193074810590878e-4), r2,
                               _mm256_set1_pd(3.02994407707441961300e-2));
  px = _mm256_fmadd_pd(px, r2, _mm256_set1_pd(9.99999999999999999910e-1));
  px = _mm256_mul_pd(px, r);
  __m256d qx = _mm256_fmadd_pd(_mm256_set1_pd(3.00198505138664455042e-6), r2,
                               _mm256_set1_pd(2.52448340349684104192e-3));
  qx = _mm256_fmadd_pd(qx, r2, _mm256_set1_pd(2.27265548208155028766e-1));
  qx = _mm256_fmadd_pd(qx, r2, _mm256_set1_pd(2.00000000000000000009e0));
  const __m256d e = _mm256_fmadd_pd(_mm256_set1_pd(2.0), _mm256_div_pd(px, _mm256_sub_pd(qx, px)),
                                    _mm256_set1_pd(1.0));
  // 2^n: n sits in the low mantissa bits of n + 1.5 2^52 (exact for |n| < 2^51); add the
  // exponent bias and shift it into the exponent field.
  const __m256d magic = _mm256_set1_pd(6755399441055744.0);
  const __m256i n =
      _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(fx, magic)), _mm256_castpd_si256(magic));
  const __m256i bits = _mm256_slli_epi64(_mm256_add_epi64(n, _mm256_set1_epi64x(1023)), 52);
  return _mm256_mul_pd(e, _mm256_castsi256_pd(bits));
}

__attribute__((target("avx2,fma"))) __m256d rbf4(__m256d d2, __m256d c, __m256d sf2) {
  const __m256d lo = _mm256_set1_pd(-708.0);
  const __m256d x = _mm256_mul_pd(c, d2);
  const __m256d under = _mm256_cmp_pd(x, lo, _CMP_LT_OQ);
  const __m256d v =
      _mm256_mul_pd(sf2, exp4(_mm256_min_pd(_mm256_max_pd(x, lo), _mm256_setzero_pd())));
  return _mm256_andnot_pd(under, v);
}

__attribute__((target("avx2,fma"))) void rbfAvx2Fma(const double* d2, long n, double c, double sf2,
                                                    double* out) {
  const __m256d cv = _mm256_set1_pd(c), sv = _mm256_set1_pd(sf2);
  long i = 0;
  for (; i + 4 <= n; i += 4) _mm256_storeu_pd(out + i, rbf4(_mm256_loadu_pd(d2 + i), cv, sv));
  if (i < n) {  // the tail through the same lanes, padded
    double in[4] = {0, 0, 0, 0}, res[4];
    for (long t = i; t < n; ++t) in[t - i] = d2[t];
    _mm256_storeu_pd(res, rbf4(_mm256_loadu_pd(in), cv, sv));
    for (long t = i; t < n; ++t) out[t] = res[t - i];
  }
}
#endif

SimdKernel resolve(SimdKernel kernel, const char* what) {
  if (kernel == SimdKernel::Auto)
    return cpuHasAvx2Fma() ? SimdKernel::Avx2Fma : SimdKernel::Portable;
  if (kernel == SimdKernel::Avx2Fma && !cpuHasAvx2Fma())
    throw std::invalid_argument(std::string(what) + ": this CPU has no AVX2 and FMA");
  return kernel;
}

}  // namespace

bool cpuHasAvx2Fma() {
#ifdef EBBA_SIMD_X86
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

double symmetricQuadForm(const Eigen::Ref<const Eigen::MatrixXd>& a,
                         const Eigen::Ref<const Eigen::VectorXd>& k, SimdKernel kernel) {
  if (a.rows() != a.cols() || k.size() != a.rows())
    throw std::invalid_argument("symmetricQuadForm: a must be square and k of its size");
  if (resolve(kernel, "symmetricQuadForm") == SimdKernel::Portable) return portable(a, k);
#ifdef EBBA_SIMD_X86
  return avx2Fma(a.data(), static_cast<long>(a.outerStride()), k.data(), a.rows());
#else
  return portable(a, k);
#endif
}

void symmetricQuadForms(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& ks,
                        Eigen::Ref<Eigen::VectorXd> out, SimdKernel kernel) {
  if (a.rows() != a.cols() || ks.rows() != a.rows() || out.size() != ks.cols())
    throw std::invalid_argument(
        "symmetricQuadForms: a must be square, ks of its rows and out of ks' columns");
  const SimdKernel k = resolve(kernel, "symmetricQuadForms");
  Eigen::Index b = 0;
#ifdef EBBA_SIMD_X86
  if (k == SimdKernel::Avx2Fma) {
    double q[4];
    for (; b + 4 <= ks.cols(); b += 4) {
      avx2Fma4(a.data(), static_cast<long>(a.outerStride()), ks.col(b).data(),
               static_cast<long>(ks.outerStride()), a.rows(), q);
      out.segment(b, 4) = Eigen::Map<const Eigen::Vector4d>(q);
    }
  }
#endif
  for (; b < ks.cols(); ++b) out(b) = symmetricQuadForm(a, ks.col(b), k);
}

void rbfValues(const Eigen::Ref<const Eigen::VectorXd>& d2, double c, double sf2,
               Eigen::Ref<Eigen::VectorXd> out, SimdKernel kernel) {
  if (out.size() != d2.size())
    throw std::invalid_argument("rbfValues: out must have the size of d2");
  if (resolve(kernel, "rbfValues") == SimdKernel::Portable) {
    out = sf2 * (c * d2.array()).exp();
    return;
  }
#ifdef EBBA_SIMD_X86
  rbfAvx2Fma(d2.data(), d2.size(), c, sf2, out.data());
#endif
}

void squaredDistances(const Eigen::Ref<const Eigen::MatrixXd>& xs,
                      const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out,
                      SimdKernel kernel) {
  if (x.size() != xs.rows() || out.size() != xs.cols())
    throw std::invalid_argument("squaredDistances: x must have the rows of xs, out its columns");
  if (resolve(kernel, "squaredDistances") == SimdKernel::Portable) {
    out = (xs.colwise() - x).colwise().squaredNorm().transpose();
    return;
  }
#ifdef EBBA_SIMD_X86
  distancesAvx2Fma(xs.data(), static_cast<long>(xs.outerStride()), xs.rows(), xs.cols(), x.data(),
                   out.data());
#endif
}

}  // namespace ebba::adaptation
