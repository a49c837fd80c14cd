// Families poly-sturm and poly: the tangle cube
// x⁴ - 5x² + y⁴ - 5y² + z⁴ - 5z² + 11.8 = 0 as a POV `polynomial`, solved
// with Sturm sequences when declared STURM=1 (`Declare=STURM=1`), else with
// POV's default quartic solver. rootray twins: poly-sturm.kdl, poly.kdl.
#include "common.inc"
#ifndef (STURM) #declare STURM = 0; #end
Cam(<0, 4.5, -10.5>, <0, 0, 0>, 40)
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)
polynomial { 4,
  xyz(4, 0, 0): 1, xyz(2, 0, 0): -5,
  xyz(0, 4, 0): 1, xyz(0, 2, 0): -5,
  xyz(0, 0, 4): 1, xyz(0, 0, 2): -5,
  xyz(0, 0, 0): 11.8
  #if (STURM) sturm #end
  clipped_by { box { -2.4, 2.4 } }
  bounded_by { clipped_by }
  rotate x*25 rotate y*-30
  Mat(0.9, 0.55, 0.2)
}
