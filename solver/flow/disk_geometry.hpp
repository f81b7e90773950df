// Exact plane geometry of circles (the projected spheres) used by the pore volumes (and,
// through their gradients, the pressure forces). Everything is exact up to round-off: areas come from Green's theorem,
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

}  // namespace porodem
