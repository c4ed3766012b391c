// The two inner loops of a SOGPR prediction (M = 200 kernel elements), with an AVX2/FMA kernel
// chosen at run time where the CPU has one: the build targets baseline x86-64 (SSE2), so Eigen's
// own products cannot use the wider units of the machine it runs on.
// - The quadratic form k^T A k of a symmetric matrix: eq. 6.4's k_*^T K^-1 k_* (40,000
//   multiply-adds as a matrix-vector product), read from the upper triangle only (half the
//   memory and the arithmetic).
// - The squared distances between a query and every kernel element (eq. 6.2's exponent).
#pragma once

#include <Eigen/Dense>

namespace ebba::adaptation {

enum class SimdKernel {
  Auto,      // Avx2Fma where the CPU has it, else Portable
  Portable,  // Eigen dot products over the columns' upper parts
  Avx2Fma,   // 256-bit fused multiply-adds (refused where the CPU lacks them)
};

// Whether this CPU runs the Avx2Fma kernels (x86-64 with AVX2 and FMA).
bool cpuHasAvx2Fma();

// k^T A k for a symmetric square A (only its upper triangle and diagonal are read) and k of
// its size. Avx2Fma on a CPU without it throws std::invalid_argument; so does a size mismatch.
// The kernels sum in different orders: they agree to rounding, not bit for bit.
double symmetricQuadForm(const Eigen::Ref<const Eigen::MatrixXd>& a,
                         const Eigen::Ref<const Eigen::VectorXd>& k,
                         SimdKernel kernel = SimdKernel::Auto);

// out(b) = ks.col(b)^T A ks.col(b) for every column of ks (n x B): symmetricQuadForm of each,
// with every element of A read once for four columns at a time (the products are bound by
// memory, not arithmetic, at n = 200). Same errors as symmetricQuadForm.
void symmetricQuadForms(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& ks,
                        Eigen::Ref<Eigen::VectorXd> out, SimdKernel kernel = SimdKernel::Auto);

// out(i) = sf2 exp(c d2(i)) for c <= 0: the RBF kernel of eq. 6.2 from squared distances. The
// Avx2Fma kernel evaluates exp as Eigen and Cephes do (range reduction by ln 2, a rational
// approximation on [-ln2/2, ln2/2]), within 2 ulp of std::exp, and gives 0 where c d2 < -708
// (std::exp: a subnormal below 1e-307 there). Same errors as the others.
void rbfValues(const Eigen::Ref<const Eigen::VectorXd>& d2, double c, double sf2,
               Eigen::Ref<Eigen::VectorXd> out, SimdKernel kernel = SimdKernel::Auto);

// out(i) = |x - X.col(i)|^2 for every column of X (D x n; x of size D, out of size n). Avx2Fma
// on a CPU without it or a size mismatch throws std::invalid_argument. The kernels sum in
// different orders: they agree to rounding.
void squaredDistances(const Eigen::Ref<const Eigen::MatrixXd>& xs,
                      const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out,
                      SimdKernel kernel = SimdKernel::Auto);

}  // namespace ebba::adaptation
