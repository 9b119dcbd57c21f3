// The paper's test function on G_N: the "ansatz" of Kyatkin & Chirikjian (IJRR 1999, §4.2,
// eq. 18), a model of the workspace density of a planar binary manipulator that the paper
// convolves with itself to compare the discrete-motion-group transform with the continuum.
#pragma once

#include "dmg/core/grid.hpp"

namespace dmg {

/// The constants of eq. (18); the defaults are the paper's values (§4.2).
struct AnsatzParams {
  double c1 = 0.9;       ///< radius of the ridge at θ = 0
  double c2 = 0.6;       ///< radius of the ridge at θ = π
  double c3 = 0.8;       ///< strength of the (1 + c3 cos θ)² orientation weight
  double c4 = 0.5;       ///< the ridge's direction turns by c4·θ
  double c5 = 5.66;      ///< overall scale
  double sigma1 = 0.15;  ///< radial width (metres)
  double sigma2 = 0.46;  ///< angular width (radians)
};

/// Eq. (18) at the state (x, y, θ):
///   f'(r, φ', θ) = c5 · N(r; x(θ), σ1) · (1 + c3 cos θ)² · N(wrap(φ' − c4 θ); 0, σ2),
/// with N(·; μ, σ) the normal pdf, r = |(x, y)|, φ' ∈ (−π, π] the polar angle of (x, y)
/// (φ' = 0 at the origin), x(θ) = ½(1 + cos θ)c1 + ½(1 − cos θ)c2, and θ reduced into
/// (−π, π] first, as the paper assumes (so f' is 2π-periodic in θ; note that c4·θ, and hence
/// f', jumps at θ = π, as in the paper).
///
/// wrap() maps φ' − c4θ into (−π, π]. This is our reading of "the density function is
/// assumed to be 2π-periodic": the angular factor is then a function of the direction of
/// (x, y) alone, continuous all around the circle (its only kink, opposite the ridge, has
/// height N(π; 0, σ2) ≈ 7e−11 of the peak for σ2 = 0.46), so f' is smooth in space. Without
/// wrap() it would jump across the negative x axis whenever c4θ ≠ 0.
double ansatz(double x, double y, double theta, const AnsatzParams& params = {});

/// Eq. (18) sampled at the cell centres of `spec` and at θ_j = 2πj/N (taken in (−π, π]:
/// θ_j − 2π for j > N/2, exactly π for j = N/2).
template <class T>
Field<T> sampleAnsatz(const GridSpec& spec, const AnsatzParams& params = {});

}  // namespace dmg
