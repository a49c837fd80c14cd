// Family quadrics: sphere, open cylinder, open cone frustum, paraboloid and
// one-sheet hyperboloid (POV `quadric`, clipped) on a 10x10 square of plane.
// rootray twin: quadrics.kdl. POV-Ray is left-handed: every z is negated.
#include "common.inc"
Cam(<0, 7, -13>, <0, 0.5, 0>, 50)
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)

plane { y, 0 clipped_by { box { <-5, -1, -5>, <5, 1, 5> } } Mat(0.75, 0.75, 0.7) }
sphere { <-3, 1, -1>, 1 Mat(0.9, 0.3, 0.25) }
cylinder { <-1.2, 0, 1.5>, <-1.2, 1.8, 1.5>, 0.6 open Mat(0.3, 0.6, 0.9) }
cone { <0.6, 0, -1.2>, 1.0, <0.6, 1.8, -1.2>, 0.1 open Mat(0.9, 0.75, 0.3) }
// (x - 2.8)² + (z + 1.2)² - 0.8 y = 0 (rootray: z - 1.2).
quadric { <1, 0, 1>, <0, 0, 0>, <-5.6, -0.8, 2.4>, 9.28
  clipped_by { box { <1.5, 0, -2.5>, <4.1, 2.0, 0.1> } } Mat(0.4, 0.8, 0.4) }
// (x - 2.6)² + (z - 2)² - (y - 1)² / 1.5 - 0.16 = 0 (rootray: z + 2).
quadric { <1, -2/3, 1>, <0, 0, 0>, <-5.2, 4/3, -4.0>, 6.76 + 4 - 2/3 - 0.16
  clipped_by { box { <1.6, 0, 1.0>, <3.6, 2.0, 3.0> } } Mat(0.8, 0.45, 0.85) }
