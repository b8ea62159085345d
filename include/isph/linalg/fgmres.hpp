#pragma once
// Flexible GMRES (Saad 1993, SIAM J. Sci. Comput. 14:461, Algorithm 2.2): restarted GMRES,
// right-preconditioned, with a preconditioner that may change from one iteration to the next
// (an inner iterative solve stopped at a tolerance), which it tolerates because it keeps the
// preconditioned vectors z_j = M_j^-1 v_j and forms x = x_0 + Z y from them. The operator and
// the preconditioner are callables, so the matrix need not exist: the Jacobian-free
// Newton-Krylov method applies J by a difference of residuals (Knoll & Keyes 2004, J. Comput.
// Phys. 193:357; scheme/generalized_viscosity.hpp).
//
// Within a cycle the residual is the recurrence's |g_(j+1)| (Givens rotations on the
// Hessenberg matrix, modified Gram-Schmidt), exact in exact arithmetic; at a restart it is
// recomputed from the operator. The vectors are kept between solves (no allocation once the
// size has settled). Dot products and norms are Eigen's, sequential: the same bits for any
// thread count.
#include <algorithm>
#include <cmath>
#include <vector>

#include "isph/linalg/solver.hpp"

namespace isph::linalg {

struct FgmresSettings {
  Real tolerance = 1e-6;      ///< on |b - A x| / |b|
  int restart = 30;           ///< Krylov vectors of one cycle
  int max_iterations = 1000;  ///< operator applications, over the cycles
};

class Fgmres {
 public:
  /// Solves A x = b from the x passed in (zeros if it has another size), with apply(w, out):
  /// out = A w, and precondition(v, z): z ~ M^-1 v. iterations: the operator applications
  /// of the Krylov vectors (a restart's residual not counted); residual: the last estimate.
  template <class Apply, class Precondition>
  SolveResult solve(Apply&& apply, Precondition&& precondition, const Vector& b, Vector& x, const FgmresSettings& s) {
    const Eigen::Index n = b.size();
    SolveResult out{0, 0.0, false};
    if (x.size() != n) x.setZero(n);
    const Real bnorm = b.norm();
    if (n == 0 || !(bnorm > 0.0)) {
      x.setZero(n);
      out.converged = true;
      return out;
    }
    const int m = std::max(1, s.restart);
    V_.resize(static_cast<std::size_t>(m) + 1);
    Z_.resize(static_cast<std::size_t>(m));
    H_.setZero(m + 1, m);
    cs_.setZero(m);
    sn_.setZero(m);
    g_.setZero(m + 1);
    y_.setZero(m);  // its first k entries are a cycle's: one size for every cycle
    bool zero_start = x.isZero(0.0);
    for (;;) {
      // r = b - A x (b itself from a zero start: no operator application).
      if (zero_start) {
        r_ = b;
      } else {
        apply(x, w_);
        r_ = b - w_;
      }
      zero_start = false;
      const Real beta = r_.norm();
      out.residual = beta / bnorm;
      if (out.residual <= s.tolerance) {
        out.converged = true;
        return out;
      }
      if (out.iterations >= s.max_iterations) return out;
      V_[0] = r_ / beta;
      H_.setZero();
      g_.setZero();
      g_[0] = beta;
      int k = 0;  // columns of this cycle
      bool done = false;
      while (k < m && out.iterations < s.max_iterations && !done) {
        const auto j = static_cast<std::size_t>(k);
        precondition(V_[j], Z_[j]);
        apply(Z_[j], w_);
        ++out.iterations;
        for (int i = 0; i <= k; ++i) {
          H_(i, k) = w_.dot(V_[static_cast<std::size_t>(i)]);
          w_ -= H_(i, k) * V_[static_cast<std::size_t>(i)];
        }
        const Real h = w_.norm();
        H_(k + 1, k) = h;
        // h = 0: the Krylov space holds the solution (a "lucky breakdown").
        if (h > 0.0) V_[j + 1] = w_ / h;
        for (int i = 0; i < k; ++i) {
          const Real a = cs_[i] * H_(i, k) + sn_[i] * H_(i + 1, k);
          H_(i + 1, k) = -sn_[i] * H_(i, k) + cs_[i] * H_(i + 1, k);
          H_(i, k) = a;
        }
        const Real d = std::hypot(H_(k, k), H_(k + 1, k));
        cs_[k] = d > 0.0 ? H_(k, k) / d : 1.0;
        sn_[k] = d > 0.0 ? H_(k + 1, k) / d : 0.0;
        H_(k, k) = d;
        H_(k + 1, k) = 0.0;
        g_[k + 1] = -sn_[k] * g_[k];
        g_[k] = cs_[k] * g_[k];
        ++k;
        out.residual = std::abs(g_[k]) / bnorm;
        done = out.residual <= s.tolerance || !(h > 0.0);
      }
      // y = H^-1 g on the k columns (upper triangular after the rotations), x += Z y. A zero
      // diagonal (a singular operator on the Krylov space) ends the solve unconverged.
      y_.head(k) = g_.head(k);
      for (int i = k - 1; i >= 0; --i) {
        Real sum = y_[i];
        for (int l = i + 1; l < k; ++l) sum -= H_(i, l) * y_[l];
        if (!(std::abs(H_(i, i)) > 0.0)) return out;
        y_[i] = sum / H_(i, i);
      }
      for (int i = 0; i < k; ++i) x += y_[i] * Z_[static_cast<std::size_t>(i)];
      if (out.residual <= s.tolerance) {
        out.converged = true;
        return out;
      }
      if (out.iterations >= s.max_iterations) return out;
    }
  }

 private:
  std::vector<Vector> V_, Z_;
  Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> H_;
  Vector cs_, sn_, g_, y_, r_, w_;
};

}  // namespace isph::linalg
