// Exact plane geometry of circles (the projected spheres) used by the pore volumes and the
// pressure forces. Everything is exact up to round-off: areas come from Green's theorem,
// A = 1/2 \oint (x dy - y dx), over the boundary of the covered region, made of circular
// arcs (each circle's part inside the triangle and outside every other disk) and straight
// pieces (the triangle's edges inside the union of the disks). Pairwise and triple overlaps
// are therefore counted once, whatever the configuration (a disk poking through the
// opposite edge, one disk inside another, three disks over one point).
// Lengths [m], areas [m2], angles [rad].
#pragma once

namespace porodem {

struct Disk {
  double x = 0, y = 0, r = 0;
};

// Area of the triangle (CCW or CW) not covered by the union of `disks` [m2].
// With `gradient` (2 n + 6 entries, may be null): dA/dx, dA/dy of each disk's centre
// (entries 2k, 2k + 1) and of each triangle vertex (entries 2n + 2k, 2n + 2k + 1) [m], from
// Reynolds' transport theorem dA/dt = \oint_{void} v . n_out ds: a moving disk carries the
// arcs it contributes to the void's outline, a moving vertex the void parts of its two
// edges with the linear weight of its end.
double triangle_void_area(const double px[3], const double py[3], const Disk* disks, int n,
                          double* gradient = nullptr);

// Integrals over the part of the circle of `c` that lies in the angular sector
// [start, start + span] (span in [0, 2 pi]) and outside every disk of `others`:
// angle = its total angle, cos_integral = \int cos(theta), sin_integral = \int sin(theta).
// The outward-normal integral of that arc is r (cos_integral, sin_integral).
struct ArcIntegral {
  double angle = 0, cos_integral = 0, sin_integral = 0;
};
ArcIntegral exposed_arc(const Disk& c, double start, double span, const Disk* others, int n);

// The same for many sectors of one circle: the exposed part is found once.
class CircleExposure {
 public:
  CircleExposure(const Disk& c, const Disk* others, int n);
  ArcIntegral sector(double start, double span) const;

 private:
  struct Piece {
    double lo, hi;  // absolute angles, lo in [0, 2 pi), hi <= lo + 2 pi
  };
  Piece pieces_[48];
  int count_ = 0;
};

}  // namespace porodem
