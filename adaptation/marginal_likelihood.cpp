#include "adaptation/marginal_likelihood.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ebba::adaptation {

MarginalLikelihood::MarginalLikelihood(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y)
    : x_(x), y_(y) {
  if (x.cols() != y.rows() || x.cols() == 0)
    throw std::invalid_argument("MarginalLikelihood: x (D x n) and y (n x A) do not match");
}

LikelihoodValue MarginalLikelihood::evaluate(const GpHyperparameters& hyper,
                                             bool with_gradient) const {
  LikelihoodValue out;
  const RbfKernel kernel(hyper, static_cast<int>(x_.rows()));
  const Eigen::MatrixXd xs = kernel.scaleColumns(x_);
  Eigen::MatrixXd kf;
  const Eigen::MatrixXd k = kernel.matrix(xs, &kf);
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) return out;
  const double n = static_cast<double>(x_.cols());
  const double a = static_cast<double>(y_.cols());
  const Eigen::MatrixXd alpha = llt.solve(y_);  // K^-1 Y
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  // Eq. 6.20, one term per output: -1/2 y^T K^-1 y - 1/2 log|K| - n/2 log(2 pi).
  out.value = -0.5 * (y_.array() * alpha.array()).sum() - 0.5 * a * log_det -
              0.5 * a * n * std::log(2.0 * M_PI);
  out.ok = std::isfinite(out.value);
  if (!with_gradient || !out.ok) return out;

  // Eq. 6.22 summed over outputs: dL/dtheta = 1/2 tr(W dK/dtheta), W = alpha alpha^T - A K^-1.
  Eigen::MatrixXd w = llt.solve(Eigen::MatrixXd::Identity(k.rows(), k.cols()));
  w *= -a;
  w.noalias() += alpha * alpha.transpose();
  const int nl = static_cast<int>(hyper.lengthscales.size());
  out.grad_log.resize(2 + nl);
  const Eigen::MatrixXd v = w.cwiseProduct(kf);  // W o K_f
  // Eq. 6.23 times sigma_f: dK/dlog sigma_f = 2 K_f.
  out.grad_log(0) = v.sum();
  // Eq. 6.25 times sigma_n: dK/dlog sigma_n = 2 sigma_n^2 I.
  out.grad_log(1) = kernel.noiseVariance() * w.trace();
  if (nl == 1) {
    // Eq. 6.24 times l: dK/dlog l = K_f |x_m - x_n|^2 / l^2 = K_f r^2.
    out.grad_log(2) = 0.5 * v.cwiseProduct(pairwiseSqDist(xs, xs)).sum();
  } else {
    // ARD: dK/dlog l_d = K_f (xs_md - xs_nd)^2, summed as (a o a).rowsum(V) - a^T V a.
    const Eigen::VectorXd rs = v.rowwise().sum();
    const Eigen::MatrixXd vx = v * xs.transpose();  // n x D
    for (int d = 0; d < nl; ++d) {
      const auto row = xs.row(d);
      out.grad_log(2 + d) = row.array().square().matrix().dot(rs) - row.dot(vx.col(d));
    }
  }
  return out;
}

Eigen::VectorXd MarginalLikelihood::gradient(const GpHyperparameters& hyper) const {
  const LikelihoodValue v = evaluate(hyper, true);
  if (!v.ok) throw std::runtime_error("MarginalLikelihood: kernel matrix not positive definite");
  const Eigen::VectorXd theta = hyper.toLog().array().exp().matrix();
  return v.grad_log.cwiseQuotient(theta);  // d/dtheta = (d/dlog theta) / theta
}

HyperOptResult MarginalLikelihood::maximize(const GpHyperparameters& start,
                                            const HyperOptOptions& o) const {
  const int p = start.count();
  Eigen::VectorXd lo(p), hi(p);
  lo(0) = std::log(o.min_signal_std);
  hi(0) = std::log(o.max_signal_std);
  lo(1) = std::log(o.min_noise_std);
  hi(1) = std::log(o.max_noise_std);
  lo.tail(p - 2).setConstant(std::log(o.min_lengthscale));
  hi.tail(p - 2).setConstant(std::log(o.max_lengthscale));

  Eigen::VectorXd theta = start.toLog().cwiseMax(lo).cwiseMin(hi);
  HyperOptResult best;
  best.hyper = GpHyperparameters::fromLog(theta);
  LikelihoodValue cur = evaluate(best.hyper);
  best.evaluations = 1;
  if (!cur.ok) throw std::runtime_error("MarginalLikelihood: start point not positive definite");
  best.log_likelihood = cur.value;

  Eigen::VectorXd step = Eigen::VectorXd::Constant(p, o.initial_step);
  Eigen::VectorXd prev_grad = Eigen::VectorXd::Zero(p);
  double value_5_ago = cur.value;
  for (int it = 1; it <= o.max_iterations; ++it) {
    best.iterations = it;
    Eigen::VectorXd g = cur.grad_log;
    for (int i = 0; i < p; ++i) {  // eq. 6.21 with a per-parameter learning rate
      const double s = g(i) * prev_grad(i);
      if (s > 0) step(i) = std::min(step(i) * 1.2, 1.0);
      if (s < 0) {
        step(i) = std::max(step(i) * 0.5, 1e-6);
        g(i) = 0;  // do not move this parameter after a sign flip
      }
      if (g(i) > 0) theta(i) += step(i);
      if (g(i) < 0) theta(i) -= step(i);
    }
    theta = theta.cwiseMax(lo).cwiseMin(hi);
    prev_grad = g;
    const GpHyperparameters h = GpHyperparameters::fromLog(theta);
    const LikelihoodValue next = evaluate(h);
    ++best.evaluations;
    if (!next.ok) {  // stepped into an ill-conditioned region: back off
      theta = best.hyper.toLog();
      step *= 0.5;
      prev_grad.setZero();
      continue;
    }
    cur = next;
    if (cur.value > best.log_likelihood) {
      best.log_likelihood = cur.value;
      best.hyper = h;
    }
    if (it % 5 == 0) {
      if (std::abs(best.log_likelihood - value_5_ago) <=
          o.tolerance * std::max(1.0, std::abs(best.log_likelihood)))
        break;
      value_5_ago = best.log_likelihood;
    }
  }
  return best;
}

}  // namespace ebba::adaptation
