// The two-dimensional coarse-graining kernel of the fields inside the layer
// (dem-layer fields, crosscheck): the Gaussian of the base profiles along t
// (standard deviation w_t, periodic with period L) times a Gaussian along n
// (standard deviation w_n), normalised to unit integral over the plane.  The
// DEM's grain and contact sums and the continuum's area integrals are smoothed
// by this one kernel, so that the two fields compare like with like.
#pragma once

namespace granular {

class FieldKernel {
public:
  // Lengths in any one unit.  Throws std::invalid_argument unless w_t, w_n > 0
  // and the period is at least 4 w_t (three periodic images are summed).
  FieldKernel(double w_t, double w_n, double period);

  // phi(dt, dn) = along_t(dt) along_n(dn): the kernel at the separation
  // (field point - source point); each factor has unit integral.
  double point(double dt, double dn) const { return along_t(dt) * along_n(dn); }
  double along_t(double dt) const;
  double along_n(double dn) const;
  // Goldhirsch's line weight of a segment: integral_0^1 phi(r - a - s b) ds
  // for (dt, dn) = r - a (field point minus the segment's start) and the
  // segment b = (bt, bn); in closed form (error functions).
  double segment(double dt, double dn, double bt, double bn) const;

  double w_t() const { return w_t_; }
  double w_n() const { return w_n_; }
  double period() const { return period_; }
  // Beyond this separation along t or n (6 standard deviations plus the
  // segment) the kernel is below 2e-8 of its peak and is dropped.
  double reach_t() const { return 6 * w_t_; }
  double reach_n() const { return 6 * w_n_; }

private:
  double w_t_, w_n_, period_;
  double wrap(double dt) const;  // into [-period/2, period/2)
};

}  // namespace granular
