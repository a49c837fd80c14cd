// Family isosurface: a gyroid sheet |g| - 0.3 < 0,
// g = sin kx cos ky + sin ky cos kz + sin kz cos kx, k = 2.5, in a box
// (cut faces closed), turned. |grad g| <= k sqrt(3) = 4.33, so max_gradient
// 4.5 leaves no holes. rootray twin: gyroid.kdl (`implicit`, interval root
// isolation: no gradient bound). The function reads -z: POV is left-handed.
#include "common.inc"
Cam(<0, 2, -11>, <0, 0, 0>, 45)
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)
#declare K = 2.5;
isosurface {
  function { abs(sin(K*x)*cos(K*y) + sin(K*y)*cos(-K*z) + sin(-K*z)*cos(K*x)) - 0.3 }
  contained_by { box { -2, 2 } }
  max_gradient 4.5
  accuracy 0.001
  rotate x*25 rotate y*-30
  Mat(0.9, 0.7, 0.25)
}
