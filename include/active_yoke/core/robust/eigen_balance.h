// Diagonal balancing of a square matrix before its eigenvalues are computed (the scaling step of LAPACK's
// xGEBAL, which Eigen's EigenSolver does not do). A closed yoke loop mixes plant states of order 1 with
// controller states whose realization carries gains of 1e6..1e9; unbalanced, ||Phi|| reaches 1e8 and the
// eigenvalues clustered near z = 1 (Yref, slow plant modes) come out with errors of 1e-4, enough to call a
// stable loop unstable (or the reverse) when the margin to 1 is 3e-4.
#pragma once

#include <Eigen/Dense>

namespace active_yoke {

// In place: A <- D^-1 A D with D diagonal, powers of 2 (exact in floating point, so the eigenvalues are those
// of A up to the solver's own rounding), chosen so that each off-diagonal row and column 1-norm are within a
// factor of 2 of each other (Parlett and Reinsch 1969; LAPACK dgebal with job = 'S'). No allocation.
// If `scale` is given it receives d (size n) with A_balanced = diag(d)^-1 A diag(d): an eigenvector v of the
// balanced matrix is diag(d) v for A.
void balanceForEigenvalues(Eigen::Ref<Eigen::MatrixXd> A, Eigen::VectorXd* scale = nullptr);

// Eigenvalues of A computed on its balanced copy (allocates; not for the real-time path).
Eigen::VectorXcd balancedEigenvalues(const Eigen::MatrixXd& A);

}  // namespace active_yoke
